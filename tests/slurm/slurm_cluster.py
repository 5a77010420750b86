"""A real one-node Slurm cluster on localhost for the tests (Debian's slurm-wlm and munge, as
root): its own munge socket and key, its own slurm.conf (SLURM_CONF), free ports and state in
a fresh folder, so it touches nothing of a cluster the machine may already run. The daemons
run in the foreground as our children and are stopped by their pid."""
import os
import pathlib
import pwd
import shutil
import socket
import subprocess
import tempfile
import time

SBIN = pathlib.Path("/usr/sbin")


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class SlurmCluster:
    def __init__(self, cpus=8):
        # CPUs are declared (SlurmdParameters=config_overrides), not probed: the tests need a
        # node with room for more jobs than --slurm-max-running lets run, on a 2-core machine.
        self.cpus = cpus
        self.procs = []
        self.dir = None
        self.env = None

    # -- lifecycle -----------------------------------------------------------------------
    def start(self, timeout=60):
        for tool in ("slurmctld", "slurmd", "munged"):
            assert (SBIN / tool).exists(), \
                f"{SBIN / tool} is missing: run deploy/install-deps.sh (slurm-wlm, munge)"
        assert os.geteuid() == 0, "the Slurm tests start slurmctld/slurmd and need root"
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="mitralsph-slurm-"))
        self.dir.chmod(0o755)  # munged needs every folder above its socket searchable
        munge = pwd.getpwnam("munge")
        key_dir, sock_dir = self.dir / "munge", self.dir / "munge-socket"
        for d, mode in ((key_dir, 0o700), (sock_dir, 0o755)):
            d.mkdir()
            os.chown(d, munge.pw_uid, munge.pw_gid)
            d.chmod(mode)
        for d in ("spool/ctld", "spool/d", "log"):
            (self.dir / d).mkdir(parents=True)
        self.socket = sock_dir / "munge.socket"
        subprocess.run([str(SBIN / "mungekey"), "--create", "--keyfile", str(key_dir / "key")],
                       user="munge", check=True, timeout=30)
        self._spawn("munged", [str(SBIN / "munged"), "--foreground", f"--socket={self.socket}",
                               f"--key-file={key_dir / 'key'}", f"--log-file={key_dir / 'log'}",
                               f"--pid-file={sock_dir / 'munged.pid'}",
                               f"--seed-file={key_dir / 'seed'}"], user="munge")
        self._wait(lambda: self.socket.exists(), 20, "munged's socket")

        conf = self.dir / "slurm.conf"
        conf.write_text(self._conf())
        self.env = dict(os.environ, SLURM_CONF=str(conf))
        self._spawn("slurmctld", [str(SBIN / "slurmctld"), "-D", "-f", str(conf)])
        self._spawn("slurmd", [str(SBIN / "slurmd"), "-D", "-N", "localhost", "-f", str(conf)])
        self._wait(lambda: "idle" in self.run("sinfo", "-h", "-o", "%T", check=False).stdout,
                   timeout, "the node to be idle")
        return self

    def stop(self):
        if self.env:
            self.run("scancel", "--me", check=False)
            try:
                self._wait(lambda: not self.run("squeue", "-h", "--me", check=False)
                           .stdout.strip(), 30, "the queue to empty")
            except AssertionError:
                pass
        for name, proc in reversed(self.procs):
            if proc.poll() is None:
                proc.terminate()
                try:
                    proc.wait(15)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait()
        self.procs = []

    def logs(self):
        out = []
        for name in ("slurmctld.log", "slurmd.log"):
            p = self.dir / "log" / name
            if p.exists():
                out.append(f"--- {name}\n" + p.read_text(errors="replace")[-3000:])
        return "\n".join(out)

    def remove(self):
        if self.dir:
            shutil.rmtree(self.dir, ignore_errors=True)

    # -- commands ------------------------------------------------------------------------
    def run(self, *argv, check=True, timeout=30):
        r = subprocess.run(list(argv), env=self.env, capture_output=True, text=True,
                           timeout=timeout)
        if check and r.returncode != 0:
            raise AssertionError(f"{' '.join(argv)} failed ({r.returncode}): {r.stderr}")
        return r

    def jobs_named(self, name, all_states=True):
        """[(slurm id, state)] of the Slurm jobs with this name."""
        argv = ["squeue", "-h", "--me", f"--name={name}", "-o", "%i|%T"]
        if all_states:
            argv.append("--states=all")
        lines = self.run(*argv).stdout.split()
        return [tuple(line.split("|")) for line in lines if "|" in line]

    # -- internals -----------------------------------------------------------------------
    def _spawn(self, name, argv, user=None):
        log = open(self.dir / "log" / f"{name}.out", "ab")
        proc = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                env=self.env or os.environ, user=user)
        self.procs.append((name, proc))

    def _wait(self, predicate, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            for name, proc in self.procs:
                if proc.poll() is not None:
                    raise AssertionError(f"{name} exited ({proc.returncode}) while waiting for "
                                         f"{what}:\n{self._out(name)}")
            if predicate():
                return
            time.sleep(0.2)
        raise AssertionError(f"timed out after {timeout} s waiting for {what}:\n{self.logs()}")

    def _out(self, name):
        p = self.dir / "log" / f"{name}.out"
        return p.read_text(errors="replace")[-3000:] if p.exists() else ""

    def _conf(self):
        d = self.dir
        return f"""# written by tests/slurm/slurm_cluster.py
ClusterName=mitralsphtest
SlurmctldHost=localhost
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={self.socket}
CredType=cred/munge
StateSaveLocation={d}/spool/ctld
SlurmdSpoolDir={d}/spool/d
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc={d}/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SlurmdParameters=config_overrides
SchedulerParameters=sched_interval=1
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
KillWait=5
NodeName=localhost NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory=4000 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""
