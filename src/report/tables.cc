// The report's tables (tables.h).
#include "report/tables.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "report/svg.h"
#include "shankcal/angles.h"

namespace shankcal::report {
namespace {

// ------------------------------------------------------------------------- hourly table

struct HourRow {
  double t_begin_s = 0.0, t_end_s = 0.0;
  std::size_t windows = 0, informative = 0, used = 0, rest = 0, compared = 0, agreeing = 0;
  double informative_s = 0.0, rest_s = 0.0, offset_sum_deg = 0.0, sigma_sum_deg = 0.0;
  std::vector<ReseatStep> steps;
};

std::vector<HourRow> HourRows(const ReportData& d) {
  const double span_s = d.t_end_s - d.t_begin_s;
  const auto hours = static_cast<std::size_t>(std::max(1.0, std::ceil(span_s / 3600.0 - 1e-9)));
  std::vector<HourRow> rows(hours);
  for (std::size_t h = 0; h < hours; ++h) {
    rows[h].t_begin_s = d.t_begin_s + 3600.0 * static_cast<double>(h);
    rows[h].t_end_s = std::min(d.t_end_s, rows[h].t_begin_s + 3600.0);
  }
  auto row_of = [&](double t_s) -> HourRow& {
    const auto h =
        static_cast<std::size_t>(std::max(0.0, std::floor((t_s - d.t_begin_s) / 3600.0)));
    return rows[std::min(h, hours - 1)];
  };
  for (std::size_t w = 0; w < d.result.windows.size(); ++w) {
    const WindowEstimate& e = d.result.windows[w];
    const Window& window = d.segmentation.windows[w];
    HourRow& row = row_of(e.t_center_s);
    ++row.windows;
    row.offset_sum_deg += e.offset_deg;
    row.sigma_sum_deg += e.sigma_deg;
    if (e.role == WindowRole::kRest) {
      ++row.rest;
      row.rest_s += window.t_end_s - window.t_start_s;
    }
    if (e.role != WindowRole::kInformative) continue;
    ++row.informative;
    row.informative_s += window.t_end_s - window.t_start_s;
    if (e.used()) ++row.used;
    if (e.grid_deg && Observable(d)) {
      ++row.compared;
      if (std::abs(WrapHalfTurnDeg(*e.grid_deg - e.offset_deg)) <= 5.0) ++row.agreeing;
    }
  }
  for (const ReseatStep& step : d.result.steps) row_of(step.t_s).steps.push_back(step);
  return rows;
}

std::string HourNote(const HourRow& row, bool observable) {
  std::string note;
  auto add = [&](const std::string& text) { note += (note.empty() ? "" : "; ") + text; };
  if (row.informative == 0) {
    add(observable ? "not estimated: no walking (the spline is bridged by its smoothness prior)"
                   : "no walking");
  } else if (row.compared > 0 &&
             static_cast<double>(row.agreeing) < 0.7 * static_cast<double>(row.compared)) {
    add("grid and spline disagree");
  }
  for (const ReseatStep& step : row.steps)
    add("re-seat step " + Signed(step.size_deg, 1) + "\u00b0");
  return note;
}

// ------------------------------------------------------------------------- run info

// The scalar members of one JSON object as a two-column table; nested values are
// summarised (the whole JSON follows the tables).
std::string KeyValueTable(const nlohmann::json& object, const std::string& caption) {
  std::string html = "<table class=\"keyvalue\"><caption>" + Escape(caption) + "</caption><tbody>";
  for (const auto& item : object.items()) {
    const nlohmann::json& value = item.value();
    std::string text;
    if (value.is_string()) {
      text = value.get<std::string>();
    } else if (value.is_array()) {
      text = "[" + std::to_string(value.size()) + " entries]";
    } else if (value.is_object()) {
      text = "{" + std::to_string(value.size()) + " fields}";
    } else {
      text = value.dump();
    }
    html +=
        "<tr><th>" + Escape(item.key()) + "</th><td class=\"text\">" + Escape(text) + "</td></tr>";
  }
  return html + "</tbody></table>";
}

}  // namespace

std::string HourlyTable(const ReportData& d) {
  const bool observable = Observable(d);
  std::string html =
      "<table id=\"hourly-table\"><thead><tr><th>hour</th><th>from\u2013to (h:mm)</th>"
      "<th>windows</th><th>walking (informative), min</th><th>used windows</th>"
      "<th>rejected windows</th><th>rest, min</th><th>grid within 5\u00b0 of spline</th>"
      "<th>mean offset (\u00b0)</th><th>mean \u03c3 (\u00b0)</th><th "
      "class=\"text\">note</th></tr></thead><tbody>";
  HourRow total;
  std::size_t h = 0;
  for (const HourRow& row : HourRows(d)) {
    const bool unestimated = row.informative == 0;
    html +=
        std::string("<tr") + (unestimated ? " class=\"unestimated\"" : "") + "><td>" +
        std::to_string(h++) + "</td><td>" + ClockText(row.t_begin_s - d.t_begin_s) + "\u2013" +
        ClockText(row.t_end_s - d.t_begin_s) + "</td><td>" + std::to_string(row.windows) +
        "</td><td>" + Fixed(row.informative_s / 60.0, 1) + "</td><td>" + std::to_string(row.used) +
        "</td><td>" + std::to_string(row.informative - row.used) + "</td><td>" +
        Fixed(row.rest_s / 60.0, 1) + "</td><td>" +
        (row.compared > 0
             ? Fixed(100.0 * static_cast<double>(row.agreeing) / static_cast<double>(row.compared),
                     1) +
                   "%"
             : "\u2013") +
        "</td><td>" +
        (observable && row.windows > 0
             ? Fixed(row.offset_sum_deg / static_cast<double>(row.windows), 1)
             : "\u2013") +
        "</td><td>" +
        (observable && row.windows > 0
             ? Fixed(row.sigma_sum_deg / static_cast<double>(row.windows), 2)
             : "\u2013") +
        "</td><td class=\"text\">" + Escape(HourNote(row, observable)) + "</td></tr>";
    total.windows += row.windows;
    total.informative += row.informative;
    total.informative_s += row.informative_s;
    total.used += row.used;
    total.rest_s += row.rest_s;
    total.compared += row.compared;
    total.agreeing += row.agreeing;
  }
  html += "</tbody><tfoot><tr><th>all</th><th>" + ClockText(d.t_end_s - d.t_begin_s) + "</th><th>" +
          std::to_string(total.windows) + "</th><th>" + Fixed(total.informative_s / 60.0, 1) +
          "</th><th>" + std::to_string(total.used) + "</th><th>" +
          std::to_string(total.informative - total.used) + "</th><th>" +
          Fixed(total.rest_s / 60.0, 1) + "</th><th>" +
          (total.compared > 0 ? Fixed(100.0 * static_cast<double>(total.agreeing) /
                                          static_cast<double>(total.compared),
                                      1) +
                                    "%"
                              : "\u2013") +
          "</th><th></th><th></th><th></th></tr></tfoot></table>";
  return html;
}

std::string UnestimatedList(const ReportData& d, const std::vector<Stretch>& stretches) {
  if (stretches.empty()) {
    return "<p id=\"unestimated-list\">Every stretch of the recording has walking within 10 "
           "minutes.</p>";
  }
  std::string html =
      "<p>Stretches of 10 minutes or more without an informative (walking) window, "
      "where the offset could not be estimated from data:</p><ul id=\"unestimated-list\" "
      "class=\"columns\">";
  for (const Stretch& s : stretches) {
    html += "<li>" + ClockText(s.t_begin_s - d.t_begin_s) + "\u2013" +
            ClockText(s.t_end_s - d.t_begin_s) + " (" + Fixed((s.t_end_s - s.t_begin_s) / 60.0, 0) +
            " min)";
    if (Observable(d)) {
      double sigma_max = 0.0;
      for (int i = 0; i <= 20; ++i) {
        sigma_max = std::max(
            sigma_max, d.result.OffsetSigmaDeg(s.t_begin_s + (s.t_end_s - s.t_begin_s) * i / 20.0));
      }
      html += ": spline \u03c3 up to " + Fixed(sigma_max, 2) + "\u00b0";
    }
    html += "</li>";
  }
  return html + "</ul>";
}

std::string RunInfoTables(const std::string& json_text) {
  const nlohmann::json json = nlohmann::json::parse(json_text);
  std::string html =
      KeyValueTable(nlohmann::json{{"shankcal_version", json.value("shankcal_version", "")},
                                   {"offset_observable", json.value("offset_observable", false)}},
                    "version");
  for (const char* key : {"input", "options", "solver", "windows", "cross_check"}) {
    if (json.contains(key) && json[key].is_object()) html += KeyValueTable(json[key], key);
  }
  return html;
}

}  // namespace shankcal::report
