#!/usr/bin/env bash
# The experiments that decide the model rules (docs/validation.md, "Experiments"). Each writes
# its case variants (tools/case_variant.py), runs those that share every law as one batch, and
# appends one row per case to DIR/experiments.csv (tools/experiments_table.py).
#
#   tools/experiments.sh NAME [-o DIR] [--end SECONDS] [--icedem PATH] [--wall-limit S]
#
#   packing   E2 + E6: the HSVA 0.38 m/s case with the hexagonal, square (cubic) and random
#             monolayer on the 2.8 m sheet, and the hexagonal and square sheets 1.4 and 4.2 m
#             wide (the cone on the centre line); a batch of 6 and the random sheet alone
#   strength  E3: the HSVA case at 0.38 and 0.1 m/s with sigma_b_max 0.25 and 1.0 MPa (the
#             0.5 MPa runs are the packing experiment's and the paper cases'); two batches of 2
#   breaktest the HSVA 0.38 m/s case with the break test on the elastic force only, and the
#             0.38 and 0.1 m/s cases with Eq. 3's |F_n| (a batch of 2)
#   bohai     E1: both Bohai cones with 1 ms records; one batch of 2
#   seaice    E5: both Bohai cones with Section 3's sea-ice strength (sigma_b_max 1.5 MPa); one batch
#   contactlaw E7: Hertz-Mindlin contacts against the linear law: both Bohai cones with Hertz (one
#             batch; the linear ones are the bohai experiment's) and the HSVA 0.38 m/s case with
#             each law
#   lattice   E8: the HSVA case at all four speeds on the random plate (one batch of 4; the square
#             sheet's four are the reference cases themselves), with the current contact law
#   lattice_bohai E8 on Bohai: both cones on the random plate (one batch of 2)
#   widthlow  E6 at low speed: the 0.1 m/s case on a 4.2 m wide sheet (the 2.8 m one is the
#             reference case)
#   hexcal    E10: the HSVA case at all four speeds on the hexagonal sheet with its bond strength
#             scaled by 0.77 / 1.02 = 0.755, so that the sheet's flexural strength is the regular
#             beam's (0.77 sigma_b) instead of 1.02 sigma_b; one batch of 4
#   hexcal_bohai E10 on Bohai: both cones on that sheet (one batch of 2)
#   boundary  E11: the HSVA case at 0.1 and 0.38 m/s with the sheet's back edge (x-) fixed and its
#             side edges free, against the paper's fixed side edges (one batch of 2)
#   layers2   E12: the HSVA case at 0.1 and 0.38 m/s on two layers of 16 mm spheres through the
#             32 mm thickness (simple cubic, the bonds' Young's modulus kept: K_n halved), whose
#             flexural strength 0.736 sigma_b is the regular beam's (one batch of 2). Rule fixed
#             before the runs: it is a candidate for every sheet if F0 rises from 0.1 to 0.38 m/s
#             and at 0.38 m/s F0 and Fb fall within 20% of the tank and Fc within 50%
#
# DIR defaults to runs/experiments; END (simulated seconds) to each case's own end_time. Extra
# settings for every case: ICEDEM_EXP_SET="key=value key=value" (for example plate.packing="cubic"
# to run the strength experiment on another lattice).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
if [ -x "$here/icedem.sh" ]; then
  icedem=$here/icedem.sh
  cases=$here/cases
else
  "$here/build.sh" >&2
  icedem=$here/../build/icedem
  cases=$here/../cases
fi
[ $# -ge 1 ] || { sed -n 2,39p "${BASH_SOURCE[0]}"; exit 2; }
name=$1
shift
out=runs/experiments
end=
limit=()
while [ $# -gt 0 ]; do
  case $1 in
  -o) out=$2; shift ;;
  --end) end=$2; shift ;;
  --icedem) icedem=$2; shift ;;
  --wall-limit) limit=(--wall-limit "$2"); shift ;;
  *) echo "experiments.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
  shift
done
mkdir -p "$out/cases"
read -r -a common <<<"${ICEDEM_EXP_SET:-}"
[ -n "$end" ] && common+=("run.end_time=$end")

# variant NAME BASE key=value ...: writes $out/cases/NAME.toml and prints its path
variant() {
  local v=$1 base=$2
  shift 2
  python3 "$here/case_variant.py" "$base" "$out/cases/$v.toml" "$@" "${common[@]}"
  echo "$out/cases/$v.toml"
}
# batch NAME CASE...: runs the cases as one batch into $out/NAME and tabulates them
batch() {
  local b=$1
  shift
  local rc=0
  "$icedem" run "$@" -o "$out/$b" -q "${limit[@]}" || rc=$?
  [ -f "$out/experiments.csv" ] || python3 "$here/experiments_table.py" --header >"$out/experiments.csv"
  python3 "$here/experiments_table.py" "$out/$b" "$name" >>"$out/experiments.csv"
  return $rc
}

# four_speeds NAME PREFIX key=value ...: the HSVA case at its four speeds with the settings, one batch
four_speeds() {
  local b=$1 prefix=$2
  shift 2
  local list=() v
  for v in 040 100 200 380; do
    list+=("$(variant "${prefix}_v$v" "$cases/hsva/cone_v$v.toml" "$@" $hsnap)")
  done
  batch "$b" "${list[@]}"
}
# two_speeds NAME SUFFIX key=value ...: the HSVA case at 0.1 and 0.38 m/s with the settings
# (v100_SUFFIX, v380_SUFFIX), one batch
two_speeds() {
  local b=$1 suffix=$2
  shift 2
  batch "$b" "$(variant "v100_$suffix" "$cases/hsva/cone_v100.toml" "$@" $hsnap)" \
    "$(variant "v380_$suffix" "$cases/hsva/cone_v380.toml" "$@" $hsnap)"
}
# both_cones NAME SUFFIX key=value ...: both Bohai cones with the settings, one batch
both_cones() {
  local b=$1 suffix=$2
  shift 2
  batch "$b" "$(variant "upward_$suffix" "$cases/bohai/upward.toml" "$@")" \
    "$(variant "downward_$suffix" "$cases/bohai/downward.toml" "$@")"
}

hsva=$cases/hsva/cone_v380.toml
# The HSVA variants keep a snapshot a second (for the pictures), few enough to carry off a node.
hsnap=run.snapshot_interval=1.0
case $name in
packing)
  list=()
  for p in hex cubic; do
    list+=("$(variant "${p}_w2.8" "$hsva" "plate.packing=\"$p\"" $hsnap)")
  done
  for p in hex cubic; do
    for w in 1.4 4.2; do
      list+=("$(variant "${p}_w$w" "$hsva" "plate.packing=\"$p\"" "plate.width=$w" $hsnap \
        "structure.position=[3.835, $(python3 -c "print($w / 2)"), 0.0]")")
    done
  done
  batch packing "${list[@]}"
  # the random plate's radii spread (1 +- 0.1) D / 2 sets another skin: a batch of its own
  batch packing_random "$(variant random_w2.8 "$hsva" 'plate.packing="random"' $hsnap)"
  ;;
strength)
  for s in 0.25e6 1.0e6; do
    two_speeds "sigma_$s" "sigma$s" "bond.sigma_b_max=$s"
  done
  ;;
breaktest)
  batch elastic "$(variant v380_elastic "$hsva" 'bond.failure_force="elastic"' $hsnap)"
  two_speeds absolute absolute 'bond.normal_stress="absolute"'
  ;;
bohai)
  batch bohai "$(variant upward "$cases/bohai/upward.toml")" "$(variant downward "$cases/bohai/downward.toml")"
  ;;
seaice)
  batch seaice "$(variant upward_1.5MPa "$cases/bohai/upward.toml" bond.sigma_b_max=1.5e6)" \
    "$(variant downward_1.5MPa "$cases/bohai/downward.toml" bond.sigma_b_max=1.5e6)"
  ;;
contactlaw)
  batch bohai_hertz "$(variant upward_hertz "$cases/bohai/upward.toml" 'contact.model="hertz"')" \
    "$(variant downward_hertz "$cases/bohai/downward.toml" 'contact.model="hertz"')"
  batch v380_linear "$(variant v380_linear "$hsva" 'contact.model="linear"' $hsnap)"
  batch v380_hertz "$(variant v380_hertz "$hsva" 'contact.model="hertz"' $hsnap)"
  ;;
lattice)
  four_speeds lattice_random random 'plate.packing="random"'
  ;;
lattice_bohai)
  both_cones lattice_bohai random 'plate.packing="random"' run.snapshot_interval=2.0
  ;;
hexcal)
  four_speeds hexcal hexcal 'plate.packing="hex"' bond.sigma_b_max=0.3775e6
  ;;
hexcal_bohai)
  both_cones hexcal_bohai hexcal 'plate.packing="hex"' bond.sigma_b_max=0.3775e6 run.snapshot_interval=5.0
  ;;
boundary)
  two_speeds boundary back 'plate.fixed_edges=["x-"]'
  ;;
layers2)
  two_speeds layers2 layers2 ice.diameter=0.016 plate.layers=2 ice.kn=1.3e7
  ;;
widthlow)
  batch widthlow "$(variant v100_w4.2 "$cases/hsva/cone_v100.toml" plate.width=4.2 \
    'structure.position=[3.835, 2.1, 0.0]' $hsnap)"
  ;;
*)
  echo "experiments.sh: unknown experiment '$name' (packing, strength, breaktest, bohai, seaice, contactlaw, lattice, lattice_bohai, widthlow, hexcal, hexcal_bohai, boundary, layers2)" >&2
  exit 2
  ;;
esac
