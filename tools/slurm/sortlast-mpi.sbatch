#!/bin/bash
# One sortlast-mpi run on a Slurm cluster: 64 ranks, one per node (the study's set-up), every
# method of the scenario. Submit from the repository's top directory after building:
#   sbatch tools/slurm/sortlast-mpi.sbatch scenarios/table2.toml
# The scene cache must be on a file system every node sees (SORTLAST_CACHE_DIR); rank 0
# renders what it lacks before the others read it.
#SBATCH --job-name=sortlast-mpi
#SBATCH --nodes=64
#SBATCH --ntasks-per-node=1
#SBATCH --time=00:30:00
#SBATCH --output=sortlast-mpi-%j.out
set -euo pipefail
scenario=${1:-scenarios/table2.toml}
export SORTLAST_CACHE_DIR=${SORTLAST_CACHE_DIR:-$PWD/.sortlast-cache}
srun --mpi=pmix build/sortlast-mpi "$scenario" --out "results/$(basename "$scenario" .toml)-mpi-$SLURM_JOB_ID.json"
