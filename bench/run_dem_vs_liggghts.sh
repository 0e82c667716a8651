#!/bin/bash
# granula against LIGGGHTS 3.8 on the same case, side by side: the same 4900 particles, NPACK
# steps of central pull, then NRUN timed steps (dt = 1e-7 s). Each repetition runs both codes on
# one core (pinned to core 0) and on two (granula: 2 OpenMP threads, LIGGGHTS: 2 MPI ranks), so
# the ratios come from runs made minutes apart on the same machine.
# Granula also runs the timed phase alone from LIGGGHTS's own final cluster (dump.final, written
# by bench/dump_to_data.py to packed_liggghts.data): the same configuration and contact count,
# since the two codes' pull phases end in different clusters (no rotation in granula).
# usage: bench/run_dem_vs_liggghts.sh [NPACK=20000] [NRUN=20000] [REPS=3] [GRANULA=build/granula]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
npack=${1:-20000}; nrun=${2:-20000}; reps=${3:-3}
granula=${4:-$root/build/granula}
peer=$root/bench/peers/liggghts
py=/usr/bin/python3
command -v liggghts > /dev/null || { echo "liggghts not found (apt-get install liggghts)"; exit 1; }
[ -x "$granula" ] || { echo "granula not built: $granula"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
[ -f "$peer/particles_4900.data" ] || (cd "$peer" && $py gen_positions.py particles_4900.data 4900)
out=$root/bench/peers/liggghts/results/vs_granula_$(date +%Y%m%d_%H%M%S)
mkdir -p "$out"
dt=1e-7
pull_end=$($py -c "print($npack*$dt)"); end=$($py -c "print(($npack+$nrun)*$dt)")

liggghts_rate() { # log -> particle-steps/s of the timed phase, contacts per particle
  $py "$peer/parse_log.py" "$1" "$2" | awk '/ bench:/ {for (i = 1; i <= NF; i++)
    if ($i ~ /^particle_steps_per_s=/) {sub("particle_steps_per_s=", "", $i); print $i}}'
}
granula_rate() { # output -> particle-steps/s after the pull
  sed -n 's/.*after the pull .* s, \([0-9.e+]*\) particle-steps\/s/\1/p' "$1"
}
granula_contacts() { sed -n 's/.*mean coordination \([0-9.]*\),.*/\1/p' "$1"; }

table=$out/rates.txt
echo "# rep code cores particle_steps_per_s" > "$table"
for rep in $(seq 1 "$reps"); do
  for cores in 1 2; do
    log=$out/log.liggghts.np${cores}_r$rep
    (cd "$peer" && if [ "$cores" = 1 ]; then
      OMP_NUM_THREADS=1 taskset -c 0 liggghts -in in.dem_bench -var npack "$npack" \
        -var nrun "$nrun" -log "$log" > /dev/null 2>&1
    else
      OMP_NUM_THREADS=1 mpirun -np 2 liggghts -in in.dem_bench -var npack "$npack" \
        -var nrun "$nrun" -log "$log" > /dev/null 2>&1
    fi)
    l=$(liggghts_rate "$log" "$cores")
    glog=$out/log.granula.t${cores}_r$rep
    pin=(); [ "$cores" = 1 ] && pin=(taskset -c 0)
    "${pin[@]}" "$granula" run "$root/bench/cluster_bench.toml" -o "$out/granula_t$cores" \
      --threads "$cores" --set simulation.end_time="$end" --set body.central_pull_end="$pull_end" \
      > "$glog" 2>&1
    g=$(granula_rate "$glog")
    # The timed phase alone on LIGGGHTS's final cluster.
    $py "$root/bench/dump_to_data.py" "$peer/dump.final" "$peer/packed_liggghts.data" > /dev/null
    slog=$out/log.granula_same.t${cores}_r$rep
    "${pin[@]}" "$granula" run "$root/bench/cluster_bench.toml" -o "$out/granula_same_t$cores" \
      --threads "$cores" --set insertion.positions_file=peers/liggghts/packed_liggghts.data \
      --set body.central_acceleration=0 --set simulation.end_time="$($py -c "print($nrun*$dt)")" \
      > "$slog" 2>&1
    gs=$(sed -n 's/.*steps\/s, \([0-9.e+]*\) particle-steps\/s.*/\1/p' "$slog")
    echo "$rep liggghts $cores $l" >> "$table"
    echo "$rep granula $cores $g" >> "$table"
    echo "$rep granula_same $cores $gs" >> "$table"
    printf 'rep %d, %d core(s): LIGGGHTS %.4g  granula %.4g (ratio %.2f), on the LIGGGHTS cluster %.4g (ratio %.2f) particle-steps/s\n' \
      "$rep" "$cores" "$l" "$g" "$($py -c "print($g/$l)")" "$gs" "$($py -c "print($gs/$l)")"
  done
done
# Contacts per particle at the end of the timed phase (the work per particle-step).
lc=$(cd "$peer" && $py count_contacts.py dump.final | tail -1 | sed -n 's/.*contacts_per_particle=\([0-9.]*\).*/\1/p')
gc=$(granula_contacts "$out/log.granula.t1_r1")
sc=$(granula_contacts "$out/log.granula_same.t1_r1")
$py - "$table" "$lc" "$gc" "$sc" <<'PY'
import sys, statistics as st
rows = [l.split() for l in open(sys.argv[1]) if not l.startswith('#')]
med = lambda code, c: st.median(float(r[3]) for r in rows if r[1] == code and r[2] == str(c))
l1, l2, g1, g2 = med('liggghts', 1), med('liggghts', 2), med('granula', 1), med('granula', 2)
s1, s2 = med('granula_same', 1), med('granula_same', 2)
print(f"median of {len(rows)//6} repetitions, particle-steps/s of the timed phase:")
print(f"  1 core : LIGGGHTS {l1:.4g}  granula {g1:.4g} (ratio {g1/l1:.2f})  "
      f"granula on the LIGGGHTS cluster {s1:.4g} (ratio {s1/l1:.2f})")
print(f"  2 cores: LIGGGHTS {l2:.4g}  granula {g2:.4g} (ratio {g2/l2:.2f})  "
      f"granula on the LIGGGHTS cluster {s2:.4g} (ratio {s2/l2:.2f})")
print(f"  speed-up 1 -> 2 cores: LIGGGHTS {l2/l1:.2f}  granula {g2/g1:.2f}  "
      f"granula on the LIGGGHTS cluster {s2/s1:.2f}")
print(f"  contacts per particle at the end: LIGGGHTS {sys.argv[2]}  granula {sys.argv[3]}  "
      f"granula on the LIGGGHTS cluster {sys.argv[4]}")
PY
echo "logs in $out"
