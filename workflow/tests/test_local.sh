#!/usr/bin/env bash
# The workflow on one machine (CTest: Workflow.Local): three short walks, a corrupt file and
# one with no walking. Checks the statuses and the table (check_cohort.py), that a second
# run has nothing to do, that a changed option re-runs every recording, that a solver
# failure (exit 4) is the status `failed` and does not stop the others, that a manifest
# runs the recordings it lists with their own options (and a wrong row stops the run
# before any job), and that a real failure (an option shankcal does not know) fails the
# run; the Slurm profile's dry run plans every recording. Exit 77 (skipped) without
# snakemake.
# Usage: test_local.sh SHANKCAL
set -euo pipefail
shankcal=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
if ! command -v snakemake >/dev/null; then
  echo "test_local: snakemake is not installed (scripts/setup.sh installs it); skipped"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$here/make_recordings.sh" "$shankcal" rec --bad
config=(recordings=rec results=out shankcal="$shankcal")
run() { snakemake --snakefile "$here/../Snakefile" --cores 2 "$@"; }

run --config "${config[@]}" > first.log 2>&1 || { cat first.log; echo "test_local: the first run failed"; exit 1; }
python3 "$here/check_cohort.py" out rec walk_a=ok walk_b=ok walk_c=ok corrupt=bad_input \
  sitting=unobservable

run -n --config "${config[@]}" > again.log 2>&1
grep -q "Nothing to be done" again.log || {
  cat again.log; echo "test_local: a second run has something to do"; exit 1; }

run -n --config "${config[@]}" knot_spacing=60 > changed.log 2>&1
grep -Eq "^calibrate +5 " changed.log || {
  cat changed.log; echo "test_local: a changed option does not re-run all 5 recordings"; exit 1; }

# The Slurm profile parses and plans the same jobs (the run through Slurm: test_slurm.sh).
run -n --profile "$here/../profiles/slurm" --config recordings=rec results=out_plan \
  shankcal="$shankcal" > plan.log 2>&1 || { cat plan.log; echo "test_local: the Slurm profile's dry run failed"; exit 1; }
grep -Eq "^calibrate +5 " plan.log || {
  cat plan.log; echo "test_local: the Slurm profile's dry run does not plan 5 recordings"; exit 1; }

# Exit 4 (the solver found no usable solution) is the recording's status `failed`, and the
# others go on. No real recording is known to make the solver fail, so a wrapper makes
# shankcal exit 4 on one file, as the tool does: a message and nothing written.
mkdir fails && cp rec/walk_a.csv rec/walk_b.csv fails/
cat > fake_shankcal.sh <<EOF
#!/usr/bin/env bash
if [ "\$1" = calibrate ] && [ "\$(basename "\$2")" = walk_b.csv ]; then
  echo "shankcal: solver failure: (from test_local.sh)" >&2; exit 4
fi
exec "$shankcal" "\$@"
EOF
chmod +x fake_shankcal.sh
run --config recordings=fails results=out_fails shankcal="$PWD/fake_shankcal.sh" \
  > fails.log 2>&1 || { cat fails.log; echo "test_local: exit 4 failed the run"; exit 1; }
python3 "$here/check_cohort.py" out_fails fails walk_a=ok walk_b=failed

# A manifest lists the recordings to run, each with options of its own: walk_a written by
# a device whose x is the sensor's z and whose z is its -x needs --axes=-z,y,x, and walk_b
# none; walk_c, in the folder but not listed, is not run.
mkdir listed && cp rec/walk_b.csv rec/walk_c.csv listed/
python3 - rec/walk_a.csv listed/walk_a_turned.csv <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
col = {n: i for i, n in enumerate(lines[0].split(","))}
out = [lines[0]]
for line in lines[1:]:
    f = line.split(",")
    for x, z in (("gx", "gz"), ("ax", "az")):
        sensor_x, sensor_z = f[col[x]], f[col[z]]
        f[col[x]] = sensor_z
        f[col[z]] = sensor_x[1:] if sensor_x.startswith("-") else "-" + sensor_x
    out.append(",".join(f))
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
printf 'recording,axes,knot_spacing\nwalk_a_turned.csv,"-z,y,x",60\nwalk_b,,\n' > cohort.csv
run --config recordings=listed results=out_listed shankcal="$shankcal" manifest=cohort.csv \
  > listed.log 2>&1 || { cat listed.log; echo "test_local: the manifest's run failed"; exit 1; }
python3 "$here/check_cohort.py" out_listed listed walk_a_turned=ok walk_b=ok
grep -q -- '--axes=-z,y,x --knot-spacing=60' out_listed/cohort.csv || {
  cat out_listed/cohort.csv; echo "test_local: cohort.csv does not show walk_a_turned's options"; exit 1; }
# A changed cell re-runs its recording alone.
printf 'recording,axes,knot_spacing\nwalk_a_turned.csv,"-z,y,x",90\nwalk_b,,\n' > changed_cohort.csv
run -n --config recordings=listed results=out_listed shankcal="$shankcal" \
  manifest=changed_cohort.csv > changed_cell.log 2>&1
grep -Eq "^calibrate +1 " changed_cell.log || {
  cat changed_cell.log; echo "test_local: a changed manifest cell does not re-run one recording"; exit 1; }
# A row that cannot be right stops the run before any job, naming its line and column.
printf 'recording,axes\nwalk_b,\nwalk_z,\n' > bad_cohort.csv
if run -n --config recordings=listed results=out_bad_manifest shankcal="$shankcal" \
     manifest=bad_cohort.csv > bad_manifest.log 2>&1; then
  cat bad_manifest.log; echo "test_local: a manifest naming a missing file did not fail"; exit 1
fi
grep -q "bad_cohort.csv, line 3, column recording: listed/walk_z.csv does not exist" \
  bad_manifest.log || { cat bad_manifest.log; echo "test_local: the manifest error is unclear"; exit 1; }

mkdir one && cp rec/walk_a.csv one/
if run --config recordings=one results=out_bad shankcal="$shankcal" no_such_option=1 \
     > bad.log 2>&1; then
  cat bad.log; echo "test_local: a usage error (exit 1) did not fail the run"; exit 1
fi
grep -q "no-such-option" out_bad/walk_a/calibrate.log || {
  cat bad.log; echo "test_local: the failed job's log does not name the option"; exit 1; }
echo "test_local: ok"
