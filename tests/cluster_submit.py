"""A stand-in for ``sbatch`` in the cluster test: submits a Snakemake jobscript on this machine.

``python tests/cluster_submit.py RECORD_DIR JOBSCRIPT``, given to Snakemake as
``--executor cluster-generic --cluster-generic-submit-cmd "python tests/cluster_submit.py DIR"``
(Snakemake appends the jobscript). Like a batch system, it starts the job as its own process
group in the background and prints a job id at once; it records the job's properties (the
JSON line Snakemake writes into every jobscript: rule, threads, resources) as
``RECORD_DIR/<id>.json`` and the job's output as ``RECORD_DIR/<id>.out``. Snakemake learns that
the job ended from the marker files its jobscript writes (cluster-generic without a status
command).
"""
import re
import subprocess
import sys
import uuid
from pathlib import Path


def main(argv) -> int:
    record_dir, jobscript = Path(argv[0]), Path(argv[-1])
    text = jobscript.read_text()
    found = re.search(r"^# properties = (.*)$", text, re.M)
    if found is None:
        print(f"{jobscript}: no '# properties = ' line", file=sys.stderr)
        return 1
    job_id = uuid.uuid4().hex[:12]
    record_dir.mkdir(parents=True, exist_ok=True)
    (record_dir / f"{job_id}.json").write_text(found.group(1))
    with open(record_dir / f"{job_id}.out", "w") as out:
        subprocess.Popen(["/bin/sh", str(jobscript)], stdout=out, stderr=subprocess.STDOUT,
                         stdin=subprocess.DEVNULL, start_new_session=True)
    print(job_id)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
