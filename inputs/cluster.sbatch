#!/usr/bin/env bash
#SBATCH --job-name=jamvib
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=32
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=jamvib-%j.log
# jamvib's main job over several nodes: a Slurm batch script (sbatch) around inputs/main.sh.
#
#   sbatch [--nodes N --ntasks-per-node P] inputs/cluster.sbatch [main.sh options]
#   e.g. sbatch --nodes 4 inputs/cluster.sbatch --system bidisperse --n 1000000 --dumps 60 --out /scratch/$USER/n1e6
#
# Outside Slurm it runs on this machine with SLURM_NTASKS ranks (default: the cores).
#
# Rank layout. One realisation at a time (--jobs 1), each on all the allocation's tasks
# (--ranks $SLURM_NTASKS), launched by the same Open MPI's mpiexec (MPIEXEC overrides it),
# which takes the nodes and slots from Slurm's allocation:
#   - LAMMPS splits the box into one spatial domain per rank (its default brick grid), so the
#     MD scales with the ranks down to ~10^3-10^4 particles per rank;
#   - `jamvib modes` assembles each frame's dynamical matrix over all ranks (rows in blocks
#     of particles) and factorises it with MUMPS over all of them: one frame at a time,
#     every rank taking part (MUMPS's memory is spread, the time per shift falls with
#     the ranks far less than linearly; analyzer/doc/modes.md, "Large systems");
#   - `jamvib structure` and `chi` give each rank whole frames (frame k to rank k mod P);
#     `sq`, `jamming`, `alpha`, `states`, `summary`, the figures and the page run on one.
# I/O pattern. The output folder (--out) must be on a filesystem every node sees (not
# node-local /tmp). LAMMPS writes one binary dump per frame (--dump-format binary: rank 0
# gathers and writes N x 8 doubles per frame, 640 MB at N = 10^6; 60 frames are 38 GB);
# every analyzer rank reads each frame it needs whole (structure: its own frames; modes:
# every frame on every rank, each rank keeping its block of rows), and results are written
# by rank 0 only, each file atomically. Interrupted by the time limit, the same command
# resubmitted skips the finished MD and resumes the analyses from the frames written.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# Under sbatch the script runs from a copy in Slurm's spool: find main.sh from the submit folder
# (the jamvib sources), else from the installed jamvib on PATH (P/share/jamvib/inputs).
[ -f "$here/main.sh" ] || here="${SLURM_SUBMIT_DIR:-$PWD}/inputs"
if [ ! -f "$here/main.sh" ] && command -v jamvib >/dev/null; then
  here="$(dirname "$(command -v jamvib)")/../share/jamvib/inputs"
fi
[ -f "$here/main.sh" ] || { echo "cluster.sbatch: cannot find inputs/main.sh (submit from the jamvib folder, or source P/bin/jamvib-env.sh of an install)" >&2; exit 1; }
ranks=${SLURM_NTASKS:-$(nproc)}
export MPIEXEC=${MPIEXEC:-mpiexec}
# One BLAS thread per rank: the ranks already fill the cores.
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
echo "cluster.sbatch: ${SLURM_JOB_NUM_NODES:-1} node(s), $ranks ranks per realisation, launcher $MPIEXEC" >&2
exec bash "$here/main.sh" --ranks "$ranks" --jobs 1 --dump-format binary "$@"
