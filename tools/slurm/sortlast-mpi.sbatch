#!/bin/bash
# One sortlast-mpi run on a Slurm cluster: 64 ranks, one per node (the study's set-up), every
# method of the scenario. Submit from the repository's top directory after building:
#   sbatch tools/slurm/sortlast-mpi.sbatch scenarios/table2.toml [sortlast-mpi options]
# Another rank count (n = the number of ranks: the scenario's run.n must hold it): options on
# the command line win over the #SBATCH lines below, e.g. 2 ranks on one node:
#   sbatch --nodes=1 --ntasks-per-node=2 tools/slurm/sortlast-mpi.sbatch SCENARIO.toml
#
# srun starts the ranks itself (no mpirun) and hands them their ranks and peers over PMIx:
# `srun --mpi=list` offers pmix (pmix_v4), pmi2 and none, and Debian's Open MPI 4.1 (built on
# the system's PMIx 4, libpmix2) starts only under pmix; with pmi2 or none every rank aborts in
# MPI_Init. Slurm's pmix plugin needs libpmix.so, which comes with libpmix-dev (tools/setup.sh).
#
# Settings (environment at submission; sbatch passes it on to the job):
#   SORTLAST_MPI        the program (default build/sortlast-mpi; a path or a name on PATH), as
#                       every node sees it
#   SORTLAST_CACHE_DIR  the scene cache (default ./.sortlast-cache), on a file system every node
#                       sees: rank 0 renders what it lacks before the others read it (for
#                       --check-trace it must hold the simulator's traces: `sortlast run` first)
#   SORTLAST_MPI_OUT    the results file (default results/SCENARIO-mpi-JOBID.json)
# The job's log is sortlast-mpi-JOBID.out in the directory sbatch was called from.
#SBATCH --job-name=sortlast-mpi
#SBATCH --nodes=64
#SBATCH --ntasks-per-node=1
#SBATCH --time=00:30:00
#SBATCH --output=sortlast-mpi-%j.out
set -euo pipefail
scenario=${1:-scenarios/table2.toml}
shift $(($# > 0 ? 1 : 0))
# checked here: srun would start every rank just to fail each with the same message
program=$(command -v "${SORTLAST_MPI:-build/sortlast-mpi}") ||
  { echo "sortlast-mpi.sbatch: ${SORTLAST_MPI:-build/sortlast-mpi}: no such program (set SORTLAST_MPI)" >&2; exit 1; }
[[ -f $scenario ]] || { echo "sortlast-mpi.sbatch: $scenario: no such scenario" >&2; exit 1; }
export SORTLAST_CACHE_DIR=${SORTLAST_CACHE_DIR:-$PWD/.sortlast-cache}
out=${SORTLAST_MPI_OUT:-results/$(basename "$scenario" .toml)-mpi-$SLURM_JOB_ID.json}
mkdir -p "$(dirname "$out")"
echo "sortlast-mpi.sbatch: $SLURM_NTASKS ranks on $SLURM_JOB_NUM_NODES nodes ($SLURM_JOB_NODELIST), $scenario, cache $SORTLAST_CACHE_DIR"
srun --mpi=pmix "$program" "$scenario" --out "$out" "$@"
