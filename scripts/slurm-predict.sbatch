#!/usr/bin/env bash
# A DEM study over Slurm: one rank per node, each rank using every core of its node (OpenMP), the
# prediction cache on a filesystem every node sees (docs/reference/mpi.md). Edit the #SBATCH lines
# and the paths, then:  sbatch scripts/slurm-predict.sbatch
# A rerun (after a time limit or a node failure) resumes from the cache: resubmit it as it is.
#SBATCH --job-name=draftlab-dem
#SBATCH --nodes=24
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=04:00:00
#SBATCH --output=draftlab-dem-%j.log
set -euo pipefail

exe=${DRAFTLAB:-draftlab}                     # built with -DDRAFTLAB_MPI=ON
treatments=${TREATMENTS:-$HOME/study/treatments.csv}
cache=${CACHE:-$HOME/study/dem-cache}         # shared: NFS, Lustre (mounted with flock), GPFS
out=${OUT:-$HOME/study/dem-predictions.csv}

export OMP_NUM_THREADS=$SLURM_CPUS_PER_TASK
export OMP_PROC_BIND=close OMP_PLACES=cores
# srun starts the ranks through PMIx (Debian's Open MPI); `mpirun` inside the allocation works too.
srun --mpi=pmix --cpu-bind=none "$exe" predict --model dem --fidelity fast \
  --treatments "$treatments" --cache "$cache" --threads "$SLURM_CPUS_PER_TASK" --out "$out"
