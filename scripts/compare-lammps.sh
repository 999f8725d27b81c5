#!/usr/bin/env bash
# Times scree and LAMMPS on the same drum states, interleaved, on this machine:
#   bash scripts/compare-lammps.sh [ROUNDS]      (default 3)
# Each round runs `scree bench --case drum --case long-drum --threads 1,2`,
# then LAMMPS (bench/lammps/drum.in) on the drum and the long drum, on one
# process and on two MPI ranks. Prints particle-steps/s per round and the
# ratio scree / LAMMPS of each round. Needs `lmp` and `mpirun` on the PATH
# (Debian: apt-get install lammps). Not part of the tests: a benchmark.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
command -v lmp >/dev/null || { echo "error: lmp not found; install LAMMPS (Debian: apt-get install lammps)" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "error: mpirun not found (Debian: apt-get install lammps brings it)" >&2; exit 2; }
cargo build --release --quiet
work=$(mktemp -d)
./target/release/scree bench --case drum --case long-drum --lammps-data "$work" 2> "$work/export.txt"
cat "$work/export.txt" >&2
# the long drum's half length, as the export states it for its LAMMPS command
halflen=$(sed -n 's|.*long-drum.data .*-var halflen \([0-9.e+-]*\).*|\1|p' "$work/export.txt")
[ -n "$halflen" ] || { echo "error: no LAMMPS command for the long drum in the export" >&2; exit 1; }
mpi=(mpirun -np 2)
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
for r in $(seq "$rounds"); do
  echo "round $r of $rounds..." >&2
  ./target/release/scree bench --case drum --case long-drum --threads 1,2 --json > "$work/scree_$r.json" 2>/dev/null
  lmp -in bench/lammps/drum.in -log "$work/drum_1_$r.log" -var data "$work/drum.data" > /dev/null
  "${mpi[@]}" lmp -in bench/lammps/drum.in -log "$work/drum_2_$r.log" -var data "$work/drum.data" > /dev/null
  long=(-var data "$work/long-drum.data" -var halflen "$halflen" -var warm 100)
  lmp -in bench/lammps/drum.in -log "$work/long-drum_1_$r.log" "${long[@]}" -var steps 300 > /dev/null
  "${mpi[@]}" lmp -in bench/lammps/drum.in -log "$work/long-drum_2_$r.log" "${long[@]}" -var steps 500 > /dev/null
done
python3 - "$work" "$rounds" <<'PY'
import json, re, sys, statistics
work, rounds = sys.argv[1], int(sys.argv[2])
def lammps(case, procs, r):
    # the last run of the log is the timed window
    text = open(f"{work}/{case}_{procs}_{r}.log").read()
    t, n, m = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", text)[-1]
    return int(m) * int(n) / float(t)
print("| case | threads / ranks | round | scree (p-s/s) | LAMMPS (p-s/s) | scree / LAMMPS |")
print("|---|---|---|---|---|---|")
ratios = {}
for case in ["drum", "long-drum"]:
    for procs in [1, 2]:
        for r in range(1, rounds + 1):
            rows = json.load(open(f"{work}/scree_{r}.json"))
            s = next(x["particle_steps_per_second"] for x in rows if x["case"] == case and x["threads"] == procs)
            l = lammps(case, procs, r)
            ratios.setdefault((case, procs), []).append(s / l)
            print(f"| {case} | {procs} | {r} | {s:.3e} | {l:.3e} | {s / l:.2f} |")
print()
for (case, procs), v in ratios.items():
    print(f"{case}, {procs} thread(s)/rank(s): scree / LAMMPS {min(v):.2f}-{max(v):.2f}, median {statistics.median(v):.2f}")
print(f"(logs and data in {work})")
PY
