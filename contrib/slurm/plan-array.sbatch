#!/bin/bash
# Runs a plan of sphpms runs as a Slurm job array: task N runs line N of the plan file.
#
#   sphpms plan report > plan.txt            # or: sphpms plan sweep SCENARIO --grid ... > plan.txt
#   sbatch --array=1-$(wc -l < plan.txt) contrib/slurm/plan-array.sbatch plan.txt
#   sphpms report --render-only              # or: sphpms sweep ... --render-only
#
# Every line is a complete `sphpms scenario ... --out reports/runs/... --cached` command: runs
# are pure functions of their parameters and the code version, so the tasks may run in any
# order on nodes that share the repository's folder. A task that finds its run finished does
# nothing; one that finds another task running it waits; a killed one is resumed from its
# checkpoint by the next task or resubmission. Run from the repository's root, with `sphpms`
# on PATH (for instance `cargo install --path .`, or set SPHPMS below).

#SBATCH --job-name=sphpms-plan
#SBATCH --cpus-per-task=2
#SBATCH --mem=4G
#SBATCH --time=04:00:00
#SBATCH --output=slurm-%A_%a.out

# Resources of one run: threads per run (results are the same on any number).
THREADS=${SLURM_CPUS_PER_TASK:-2}
SPHPMS=${SPHPMS:-sphpms}
PLAN=${1:?usage: sbatch --array=1-N plan-array.sbatch PLAN_FILE}

LINE=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$PLAN")
if [ -z "$LINE" ]; then
    echo "no line ${SLURM_ARRAY_TASK_ID} in $PLAN" >&2
    exit 1
fi
# The plan's lines start with `sphpms`; run them with the binary chosen here.
CMD="${SPHPMS} --threads ${THREADS} ${LINE#sphpms }"
echo "task ${SLURM_ARRAY_TASK_ID}: ${CMD}"
eval "${CMD}"
