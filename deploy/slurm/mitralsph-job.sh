#!/bin/sh
# The batch script of every MitralSPH job (mitralsph-server --slurm-script FILE).
#
# The server submits it with sbatch (no shell: an argv vector) as
#   sbatch --job-name=mitralsph-<job id> --chdir=<data>/jobs/<job id> --requeue
#          --cpus-per-task=N [--partition ...] [--account ...] [--time ...] [--slurm-extra ...]
#          mitralsph-job.sh  /path/to/mitralsph run scene.json -o <id>.h5 --checkpoint ...
# and this script runs those arguments, in the job's folder on shared storage. Everything after
# the script's name comes from the server's own options and the job's id (hex): no scene field.
# A study is one job array: then the arguments are <data>/slurm-array-task.sh and the array's
# list file, and that script finds the task's job folder and runs its solver command.
#
# Add your site's setup above the exec line (modules, scratch, limits). Keep the exec, so
# Slurm's signals (scancel, the time limit's SIGTERM) reach the solver, which then writes a
# checkpoint before it stops. A requeued job runs this again and resumes from that checkpoint.
#SBATCH --mem-per-cpu=2G
set -eu

# module load hdf5/1.10        # example: only if the nodes lack Debian's libhdf5
export OMP_PROC_BIND=close OMP_PLACES=cores

exec "$@"
