// TRUTH.csv, the simulator's known answer (README, "File formats").
#include "io/text_format.h"
#include "shankcal/output_files.h"
#include "shankcal/simulator.h"

namespace shankcal {

void WriteTruthCsv(const std::string& path, const SimulationTruth& truth) {
  AtomicFileWriter file(path);
  file.Write("t,offset_deg,bx,by,bz,activity\n");
  std::string row;
  for (std::size_t i = 0; i < truth.t_s.size(); ++i) {
    row.clear();
    AppendFixed(row, truth.t_s[i], 3);
    row.push_back(',');
    AppendFixed(row, truth.offset_deg[i], 5);
    AppendVector(row, truth.bias_rad_s[i], 8);
    row.push_back(',');
    row.append(ActivityLabel(truth.activity[i]));
    row.push_back('\n');
    file.Write(row);
  }
  file.Commit();
}

}  // namespace shankcal
