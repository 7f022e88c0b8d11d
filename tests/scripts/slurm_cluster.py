"""A real single-node SLURM cluster for tests (Debian's slurmctld/slurmd 22.05), in a temporary
directory, started and stopped by process id.

    with SlurmCluster() as c:      # raises SlurmUnavailable when slurm-wlm is not installed
        subprocess.run(["sbatch", ...], env=c.env)

Authentication is auth/none and cred/none (no munge daemon, nothing outside the temp dir); the
daemons run in the foreground (-D) as children of the test and are killed by their pids on exit,
also when the test fails. Needs root (SlurmUser=root), as CI has.
"""
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time


class SlurmUnavailable(Exception):
    pass


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class SlurmCluster:
    def __init__(self, cpus=None, max_array_size=1001):
        self.cpus = cpus or os.cpu_count() or 1
        self.max_array_size = max_array_size
        self.procs = []

    def __enter__(self):
        for tool in ("slurmctld", "slurmd", "sbatch", "sinfo", "scontrol"):
            if not shutil.which(tool) and not os.path.exists("/usr/sbin/" + tool):
                raise SlurmUnavailable(f"{tool} is not installed (scripts/install-deps.sh)")
        if os.geteuid() != 0:
            raise SlurmUnavailable("the test cluster runs its daemons as root")
        self.dir = tempfile.mkdtemp(prefix="mvrp_slurm_")
        os.chmod(self.dir, 0o755)
        host = socket.gethostname().split(".")[0]
        mem = 4096
        conf = os.path.join(self.dir, "slurm.conf")
        d = self.dir
        with open(conf, "w") as f:
            f.write(f"""ClusterName=mvrptest
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/none
CredType=cred/none
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0
MailProg=/bin/true
ReturnToService=2
MinJobAge=600
MaxArraySize={self.max_array_size}
SlurmdTimeout=60
NodeName={host} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={mem} State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
""")
        for sub in ("state", "spool"):
            os.makedirs(os.path.join(d, sub))
        self.env = dict(os.environ, SLURM_CONF=conf)
        self.partition = "test"
        try:
            for daemon in ("slurmctld", "slurmd"):
                with open(os.path.join(d, daemon + ".out"), "w") as log:
                    self.procs.append(subprocess.Popen([daemon, "-D"], env=self.env, stdout=log,
                                                       stderr=subprocess.STDOUT,
                                                       start_new_session=True))
            deadline = time.time() + 30
            while True:
                r = subprocess.run(["sinfo", "-h", "-N", "-o", "%t"], env=self.env,
                                   capture_output=True, text=True)
                if r.returncode == 0 and r.stdout.strip() == "idle":
                    break
                for p in self.procs:
                    if p.poll() is not None:
                        raise SlurmUnavailable(self._why(f"a daemon exited ({p.args[0]})"))
                if time.time() > deadline:
                    raise SlurmUnavailable(self._why("the node did not become idle in 30 s: " +
                                                     (r.stdout + r.stderr).strip()))
                time.sleep(0.2)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def _why(self, what):
        logs = ""
        for name in ("slurmctld.log", "slurmd.log", "slurmctld.out", "slurmd.out"):
            p = os.path.join(self.dir, name)
            if os.path.exists(p):
                with open(p) as f:
                    logs += f"\n--- {name}\n" + "".join(f.readlines()[-15:])
        return what + logs

    def job_state(self, job_id):
        r = subprocess.run(["scontrol", "-o", "show", "job", str(job_id)], env=self.env,
                           capture_output=True, text=True)
        states = []
        for line in r.stdout.splitlines():
            for kv in line.split():
                if kv.startswith("JobState="):
                    states.append(kv.split("=", 1)[1])
        return states

    def wait(self, job_id, timeout=300):
        """Waits until every element of the job is finished; returns their states."""
        deadline = time.time() + timeout
        done = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY",
                "BOOT_FAIL", "DEADLINE", "PREEMPTED"}
        while time.time() < deadline:
            states = self.job_state(job_id)
            if states and all(s in done for s in states):
                return states
            time.sleep(0.2)
        subprocess.run(["scancel", str(job_id)], env=self.env)
        raise TimeoutError(self._why(f"job {job_id} did not finish in {timeout} s"))

    def __exit__(self, *exc):
        subprocess.run(["scancel", "--full", "-u", "root"], env=getattr(self, "env", None),
                       capture_output=True, timeout=10)
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in reversed(self.procs):
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        self.procs = []
        if getattr(self, "dir", None):
            shutil.rmtree(self.dir, ignore_errors=True)
        return False
