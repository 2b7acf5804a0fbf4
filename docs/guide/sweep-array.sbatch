#!/bin/bash
# One sweep, sharded over a SLURM job array: task I of N runs the runs
# I, I+N, I+2N, ... of the sweep in sweep.toml, into the one directory the
# config names (on a file system every node sees).  Resubmit the same script
# to complete a sweep whose tasks were cancelled or hit their time limit:
# the finished runs are checked and kept, the others are run.
#SBATCH --job-name=tetrisdrag-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%A_%a.out

# numba's compiled kernels, cached once for every node (a path all of them see).
export NUMBA_CACHE_DIR="${NUMBA_CACHE_DIR:-$HOME/.cache/tetrisdrag-numba}"
# exec: scancel's and the time limit's SIGTERM reach tetrisdrag, which stops
# its runs cleanly and records the finished ones in index.csv.
exec tetrisdrag sweep --config sweep.toml --shard slurm --workers "${SLURM_CPUS_PER_TASK:-1}" -q
