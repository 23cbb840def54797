#!/bin/bash
# A segcrush sweep on a SLURM cluster: one MPI job, rank 0 deals the members
# to the other ranks as they finish (docs/sweeps.md). Every rank writes its
# own members' directories, so OUT must be on a file system all nodes share.
#
#   sbatch docs/sweep.sbatch cases/thesis/batch.yaml /shared/out/thesis_batch
#
# Sizing: rank 0 only deals (it runs no member), so N tasks run N - 1
# members at a time; a member is one serial process of about 17 MB (2-species
# or 10-species columns, nz 20) to 26 MB (10 species, nz 400, imex), see
# docs/sweeps.md "What a member costs". Every rank also reads the whole
# sweep file and checks every member's scene, one at a time, keeping a few
# kB per member (tens of MB for 10,000 members, whatever the grid). Ask
# for at most members + 1 tasks.
# A killed or timed-out job is resumed by submitting it again: members whose
# summary.json says completed with an unchanged scene are skipped.
#SBATCH --job-name=segcrush-sweep
#SBATCH --ntasks=26            # 25 members + the dealer
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=256M     # a member needs tens of MB, plus the sweep's own few kB per member
#SBATCH --time=02:00:00
#SBATCH --output=%x-%j.log
set -euo pipefail
sweep=${1:?usage: sbatch docs/sweep.sbatch SWEEP.yaml OUT_DIR [--set key=value ...]}
out=${2:?usage: sbatch docs/sweep.sbatch SWEEP.yaml OUT_DIR [--set key=value ...]}
shift 2
module load openmpi 2> /dev/null || true   # site-specific; Debian: apt-get install openmpi-bin libopenmpi-dev
# srun starts the ranks under SLURM's PMI; `mpirun -n "$SLURM_NTASKS"` works as well with OpenMPI
srun --mpi=pmix build/segcrush sweep "$sweep" --out "$out" --quiet "$@"
# the pictures, on one core, after every member is done (all members are skipped, only the pictures drawn)
build/segcrush sweep "$sweep" --out "$out" --plot --quiet "$@"
