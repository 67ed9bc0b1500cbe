#!/usr/bin/env bash
# `mpirun -n 3 ferry campaign SPEC --mpi` (rank 0 hands out instances to two worker ranks) records the
# same campaign.csv as `ferry campaign SPEC -j 1`, wall-time columns (the last five) aside.
# Usage: mpi_matches_local.sh FERRY MPIEXEC SPEC SCRATCH
set -euo pipefail
ferry=$1 mpiexec=$2 spec=$3 scratch=$4
rm -rf "$scratch"
mkdir -p "$scratch"
cd "$scratch"
"$ferry" campaign "$spec" -o local -j 1 --quiet || [ $? -eq 1 ]
# In containers (CI) OpenMPI's shared-memory single-copy path (CMA) is often not permitted; copying
# through the shared segment works everywhere.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
# --oversubscribe: three ranks on a machine that may have fewer cores; as root (CI containers),
# OpenMPI refuses to start without --allow-run-as-root.
"$mpiexec" --oversubscribe --allow-run-as-root -n 3 "$ferry" campaign "$spec" -o mpi --mpi --quiet || [ $? -eq 1 ]
strip_wall() { sed -E 's/(,[^,]*){5}$//' "$1"; }
if ! diff <(strip_wall local/campaign.csv) <(strip_wall mpi/campaign.csv); then
  echo "mpi_matches_local: the MPI campaign's records differ from -j 1's" >&2
  exit 1
fi
rows=$(($(wc -l < local/campaign.csv) - 1))
[ "$rows" -ge 2 ] || { echo "mpi_matches_local: only $rows instances ran" >&2; exit 1; }
echo "mpi_matches_local: $rows instances, identical records with -j 1 and mpirun -n 3 --mpi"
