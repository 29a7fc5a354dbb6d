#!/usr/bin/env bash
# Writes the binary seeds of the fuzz targets from the project's own writers (ctest fuzz.seeds):
# a tiny run's sample file, checkpoints, their state buffers, serialized FMU states, and the
# build's modelDescription.xml files. Nothing binary is committed.
# Needs h5repack (hdf5-tools).
# Usage: make_seeds.sh THERMODEM SEED_STATE_BUFFER FMU2 TINY_YAML FMU_BUILD_DIR OUT
set -euo pipefail
thermodem=$1 seed_state_buffer=$2 fmu=$3 tiny=$4 fmu_build=$5 out=$6
rm -rf "$out"
mkdir -p "$out"/{sample_file,checkpoint_hdf5,state_buffer,fmu_state,model_description} "$out/work"
work=$out/work

# Sample files: a periodic and a walled packing of 64 elements, and a periodic one of 27 (the
# fewest a periodic packing takes: a box side of 5.5 mean radii).
"$thermodem" pack --elements 64 --side 4.085e-4 --seed 3 --out "$out/sample_file/periodic64.h5" >/dev/null
"$thermodem" pack --elements 64 --side 4.085e-4 --seed 4 --boundary walls --out "$out/sample_file/walls64.h5" >/dev/null
"$thermodem" pack --elements 27 --side 3.06e-4 --seed 5 --out "$out/sample_file/periodic27.h5" >/dev/null

# Checkpoints of the tiny two-phase run (start, middle, final) and their state buffers.
"$thermodem" run "$tiny" --out "$work/run" --threads 1 --checkpoint-every 30 >/dev/null
for c in "$work/run/checkpoints/"*.h5; do
  name=$(basename "$c" .h5)
  cp "$c" "$out/checkpoint_hdf5/$name.h5"
  "$seed_state_buffer" "$c" "$out/state_buffer/$name.bin"
done

# Serialized FMU states of the FMI 2 FMU running the tiny scenario, at its start and after a step.
printf 'time [s],T [K]\n0,723.15\n20,713.15\n' > "$work/schedule.csv"
"$thermodem" cosim "$fmu" --schedule "$work/schedule.csv" --step 10 --out "$work/cosim" \
  --set "scenario=$tiny" --serialize-at 0 "$out/fmu_state/t0.bin" --serialize-at 10 "$out/fmu_state/t10.bin" >/dev/null
rm -f "$out/fmu_state/"*.time

# The generated model descriptions (FMI 2 and 3).
cp "$fmu_build/stage-fmi2/modelDescription.xml" "$out/model_description/fmi2.xml"
cp "$fmu_build/stage-fmi3/modelDescription.xml" "$out/model_description/fmi3.xml"

# Each HDF5 seed also in HDF5's earliest format (superblock 0, object headers 1), which has no
# metadata checksums: there a mutated shape, type or attribute reaches the reader's own checks
# instead of stopping at HDF5's checksum of the object header.
for f in "$out"/sample_file/*.h5 "$out"/checkpoint_hdf5/*.h5; do
  h5repack "$f" "${f%.h5}_v0.h5"
done

rm -rf "$work"
for d in "$out"/*/; do echo "$(basename "$d"): $(ls "$d" | wc -l) seeds, $(du -sk "$d" | cut -f1) KiB"; done
