//! `docs/cluster/sweep.slurm` on a real Slurm: a single-node cluster from Debian's `slurm-wlm` and `munge`
//! (munged, slurmctld and slurmd on this machine, in a private directory with a generated `slurm.conf`, a
//! fresh munge key and free ports), the script submitted unchanged with `sbatch --wait` as a job array of 8
//! tasks on 2 CPUs (`--cpus-per-task=1`, so that two shards write into one directory at once), merged with
//! `sweep-merge` and compared byte for byte with a one-machine sweep (points of 2 s, not 40: see
//! [`POINT_DURATION_S`]); then again with one array task
//! cancelled mid-run (`scancel`) and submitted again (`--array=I`), which resumes and merges to the same
//! bytes. Needs root (slurmd runs jobs as their user) and the packages; without them it fails, naming what
//! is missing. Everything it started is stopped when it ends, whether it passes or not.

mod common;

use common::{bin, ok};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The daemons of the test cluster, stopped (and waited for) when dropped.
struct Cluster {
    dir: tempfile::TempDir,
    conf: PathBuf,
    daemons: Vec<(&'static str, Child)>,
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // Every job of this cluster cancelled and gone first (a job step outlives slurmd), then slurmd, the
        // controller and munge.
        let _ = Command::new(tool("scancel"))
            .env("SLURM_CONF", &self.conf)
            .args(["--quiet", "--full", "--partition=test"])
            .status();
        let deadline = Instant::now() + Duration::from_secs(30);
        while Instant::now() < deadline
            && Command::new(tool("squeue"))
                .env("SLURM_CONF", &self.conf)
                .args(["-h", "-o", "%i"])
                .output()
                .is_ok_and(|o| o.status.success() && !o.stdout.is_empty())
        {
            std::thread::sleep(Duration::from_millis(200));
        }
        for (_, child) in self.daemons.iter_mut().rev() {
            let _ = Command::new("kill")
                .arg("-TERM")
                .arg(child.id().to_string())
                .status();
        }
        let deadline = Instant::now() + Duration::from_secs(20);
        for (name, child) in &mut self.daemons {
            while matches!(child.try_wait(), Ok(None)) && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(50));
            }
            if matches!(child.try_wait(), Ok(None)) {
                eprintln!("{name} did not stop on SIGTERM: killed");
                let _ = child.kill();
                let _ = child.wait();
            }
        }
    }
}

fn tool(name: &str) -> PathBuf {
    for dir in ["/usr/sbin", "/usr/bin", "/sbin", "/bin"] {
        let path = Path::new(dir).join(name);
        if path.is_file() {
            return path;
        }
    }
    panic!(
        "{name} is not installed: apt-get install slurm-wlm munge (the README's test command does)"
    );
}

fn free_port() -> u16 {
    let socket = std::net::TcpListener::bind("127.0.0.1:0").expect("a free port");
    socket.local_addr().expect("address").port()
}

/// A command of the cluster's, reading its `slurm.conf`.
fn slurm(cluster: &Cluster, name: &str) -> Command {
    let mut cmd = Command::new(tool(name));
    cmd.env("SLURM_CONF", &cluster.conf);
    cmd
}

fn stdout(output: std::process::Output, what: &str) -> String {
    assert!(
        output.status.success(),
        "{what} failed ({}): {}{}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn start_cluster() -> Cluster {
    let uid = stdout(Command::new("id").arg("-u").output().expect("id"), "id -u");
    assert_eq!(
        uid.trim(),
        "0",
        "the Slurm test runs slurmd, which needs root; run the tests as root (CI does)"
    );
    let dir = tempfile::Builder::new()
        .prefix("mrac-slurm")
        .tempdir()
        .expect("dir");
    let d = dir.path();
    for sub in ["spool", "state"] {
        std::fs::create_dir(d.join(sub)).expect("dir");
    }
    // A munge key of our own, so that nothing of the machine's munge is touched.
    let mut key = vec![0_u8; 1024];
    {
        use std::io::Read;
        std::fs::File::open("/dev/urandom")
            .and_then(|mut f| f.read_exact(&mut key))
            .expect("random key");
    }
    let key_path = d.join("munge.key");
    std::fs::write(&key_path, &key).expect("key");
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&key_path, std::fs::Permissions::from_mode(0o600)).expect("key mode");
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .expect("hostname")
        .trim()
        .to_string();
    let socket = d.join("munge.socket");
    let conf = d.join("slurm.conf");
    let (controller_port, node_port) = (free_port(), free_port());
    let at = |name: &str| d.join(name).display().to_string();
    // MinJobAge=4 (300 s by default): `sbatch --wait` polls after 2 s and lengthens its interval fourfold, up
    // to 32 s, while the interval is below a fraction of MinJobAge, which left each wait up to 30 s late.
    std::fs::write(
        &conf,
        format!(
            "ClusterName=mrac-test\n\
             SlurmctldHost={host}\n\
             SlurmUser=root\n\
             SlurmctldPort={controller_port}\n\
             SlurmdPort={node_port}\n\
             AuthType=auth/munge\n\
             AuthInfo=socket={socket}\n\
             CredType=cred/munge\n\
             StateSaveLocation={state}\n\
             SlurmdSpoolDir={spool}\n\
             SlurmctldPidFile={ctld_pid}\n\
             SlurmdPidFile={d_pid}\n\
             SlurmctldLogFile={ctld_log}\n\
             SlurmdLogFile={d_log}\n\
             ProctrackType=proctrack/linuxproc\n\
             TaskPlugin=task/none\n\
             JobAcctGatherType=jobacct_gather/none\n\
             AccountingStorageType=accounting_storage/none\n\
             MpiDefault=none\n\
             SelectType=select/cons_tres\n\
             SelectTypeParameters=CR_CPU\n\
             ReturnToService=2\n\
             KillWait=5\n\
             MinJobAge=4\n\
             NodeName={host} CPUs=2 State=UNKNOWN\n\
             PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP\n",
            socket = socket.display(),
            state = at("state"),
            spool = at("spool"),
            ctld_pid = at("slurmctld.pid"),
            d_pid = at("slurmd.pid"),
            ctld_log = at("slurmctld.log"),
            d_log = at("slurmd.log"),
        ),
    )
    .expect("slurm.conf");
    let mut cluster = Cluster {
        dir,
        conf,
        daemons: Vec::new(),
    };
    let d = cluster.dir.path().to_path_buf();
    let spawn = |cmd: &mut Command, name: &str| -> Child {
        cmd.stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("{name}: {e}"))
    };
    let munged = spawn(
        Command::new(tool("munged"))
            .arg("--foreground")
            // It refuses to run as root or with a key under /tmp unless told to.
            .arg("--force")
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--key-file={}", key_path.display()))
            .arg(format!("--pid-file={}", d.join("munged.pid").display()))
            .arg(format!("--log-file={}", d.join("munged.log").display()))
            .arg(format!("--seed-file={}", d.join("munged.seed").display())),
        "munged",
    );
    cluster.daemons.push(("munged", munged));
    wait_for(
        || socket.exists(),
        Duration::from_secs(20),
        "munged's socket",
        &cluster,
    );
    let controller = spawn(
        slurm(&cluster, "slurmctld")
            .arg("-D")
            .arg("-f")
            .arg(&cluster.conf),
        "slurmctld",
    );
    cluster.daemons.push(("slurmctld", controller));
    let node = spawn(
        slurm(&cluster, "slurmd")
            .arg("-D")
            .arg("-f")
            .arg(&cluster.conf)
            .arg("-N")
            .arg(&host),
        "slurmd",
    );
    cluster.daemons.push(("slurmd", node));
    wait_for(
        || {
            slurm(&cluster, "sinfo")
                .args(["-h", "-o", "%t"])
                .output()
                .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
        },
        Duration::from_secs(60),
        "the node to be idle",
        &cluster,
    );
    cluster
}

fn wait_for(mut done: impl FnMut() -> bool, limit: Duration, what: &str, cluster: &Cluster) {
    let start = Instant::now();
    while !done() {
        if start.elapsed() > limit {
            let logs: String = ["munged.log", "slurmctld.log", "slurmd.log"]
                .iter()
                .map(|name| {
                    let text =
                        std::fs::read_to_string(cluster.dir.path().join(name)).unwrap_or_default();
                    let tail: Vec<&str> = text.lines().rev().take(15).collect();
                    format!(
                        "--- {name}\n{}\n",
                        tail.into_iter().rev().collect::<Vec<_>>().join("\n")
                    )
                })
                .collect();
            panic!("waited {limit:?} for {what}\n{logs}");
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// Simulated seconds per point here, not the script's 40: the test runs a debug build, in which 400 points
/// of 40 s take minutes per task. A wrapper named `mecanum-mrac` on PATH adds `--set sim.duration=2` to
/// `sweep`; the script itself is submitted unchanged.
const POINT_DURATION_S: u32 = 2;

/// A working directory whose PATH finds this build's `mecanum-mrac`, through the wrapper (sbatch passes
/// the environment on).
fn work_dir(parent: &Path, name: &str) -> PathBuf {
    let work = parent.join(name);
    std::fs::create_dir_all(work.join("bin")).expect("dir");
    let wrapper = work.join("bin/mecanum-mrac");
    std::fs::write(
        &wrapper,
        format!(
            "#!/bin/sh\n\
             if [ \"$1\" = sweep ]; then shift; exec '{bin}' sweep --set sim.duration={POINT_DURATION_S} \"$@\"; fi\n\
             exec '{bin}' \"$@\"\n",
            bin = env!("CARGO_BIN_EXE_mecanum-mrac")
        ),
    )
    .expect("wrapper");
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&wrapper, std::fs::Permissions::from_mode(0o755)).expect("mode");
    work
}

fn path_with(work: &Path) -> String {
    format!(
        "{}:{}",
        work.join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    )
}

fn script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cluster/sweep.slurm")
}

/// `sbatch` of the script in `work` with `extra` options; returns the job id.
fn submit(cluster: &Cluster, work: &Path, extra: &[&str]) -> String {
    let output = slurm(cluster, "sbatch")
        .args(["--parsable", "--cpus-per-task=1"])
        .arg(format!("--chdir={}", work.display()))
        .arg(format!("--output={}/slurm-%A_%a.out", work.display()))
        .args(extra)
        .arg(script())
        .env("PATH", path_with(work))
        .output()
        .expect("sbatch");
    stdout(output, "sbatch").trim().to_string()
}

/// The files of a sweep directory that are results (not the per-shard files the merge reads).
fn results(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().expect("name").to_string_lossy().into_owned(),
                std::fs::read(&p).expect("read"),
            )
        })
        .filter(|(name, _)| !name.contains(".shard-"))
        .collect();
    files.sort();
    files
}

/// The one-machine sweep the script describes: its command with `--jobs 2`, no shard, into `out`.
fn one_machine_sweep(out: &Path) -> Vec<(String, Vec<u8>)> {
    let text = std::fs::read_to_string(script()).expect("script");
    let start = text
        .find("\nmecanum-mrac sweep ")
        .expect("the sweep command")
        + 1;
    let command = text[start..].replace("\\\n", " ");
    let command = command.lines().next().expect("one line");
    let args: Vec<String> = command
        .split_whitespace()
        .skip(2)
        .map(|a| a.trim_matches('\'').trim_matches('"').to_string())
        .collect();
    let mut kept = Vec::new();
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--jobs" | "--shard" | "--out" => i += 2,
            "--resume" => i += 1,
            _ => {
                kept.push(args[i].clone());
                i += 1;
            }
        }
    }
    assert!(kept.iter().any(|a| a == "--vary"), "parsed {kept:?}");
    ok(bin()
        .args([
            "sweep",
            "--set",
            &format!("sim.duration={POINT_DURATION_S}"),
        ])
        .args(&kept)
        .args(["--jobs", "2", "--out"])
        .arg(out)
        .output()
        .expect("runs"));
    results(out)
}

fn merge(work: &Path) -> std::process::Output {
    bin()
        .arg("sweep-merge")
        .arg(work.join("sweeps/k-lambda"))
        .output()
        .expect("runs")
}

fn task_state(cluster: &Cluster, job: &str, task: u32) -> String {
    let output = slurm(cluster, "squeue")
        .args(["-h", "-r", "-o", "%K %T", "-j", job])
        .output()
        .expect("squeue");
    String::from_utf8_lossy(&output.stdout)
        .lines()
        .find_map(|l| {
            let (index, state) = l.split_once(' ')?;
            (index == task.to_string()).then(|| state.to_string())
        })
        .unwrap_or_default()
}

#[test]
fn the_slurm_example_runs_as_a_job_array_and_merges_to_the_one_machine_bytes() {
    let cluster = start_cluster();
    let root = cluster.dir.path().to_path_buf();
    let expected = one_machine_sweep(&root.join("single"));
    assert!(
        expected.iter().any(|(name, _)| name == "sweep.csv"),
        "{:?}",
        expected.iter().map(|(n, _)| n).collect::<Vec<_>>()
    );

    // The array as written: 8 tasks, two at a time, each with --jobs 1.
    let work = work_dir(&root, "array");
    let job = submit(&cluster, &work, &["--wait"]);
    let logs: Vec<String> = (0..8)
        .map(|i| {
            std::fs::read_to_string(work.join(format!("slurm-{job}_{i}.out")))
                .unwrap_or_else(|e| panic!("task {i}'s output: {e}"))
        })
        .collect();
    for (i, log) in logs.iter().enumerate() {
        assert!(log.contains("swept 50 points"), "task {i}: {log}");
    }
    ok(merge(&work));
    assert!(
        results(&work.join("sweeps/k-lambda")) == expected,
        "the merged array differs from the one-machine sweep"
    );

    // Task 3 cancelled while it runs, then submitted again alone: it resumes from its partial file.
    let work = work_dir(&root, "cancelled");
    let job = submit(&cluster, &work, &[]);
    let partial_rows = || -> usize {
        std::fs::read_dir(work.join("sweeps/k-lambda"))
            .map(|entries| {
                entries
                    .filter_map(Result::ok)
                    .filter(|e| e.file_name().to_string_lossy().contains("shard-3-of-8"))
                    .map(|e| {
                        std::fs::read_to_string(e.path())
                            .map(|t| t.lines().count())
                            .unwrap_or(0)
                    })
                    .sum()
            })
            .unwrap_or(0)
    };
    wait_for(
        || task_state(&cluster, &job, 3) == "RUNNING" && partial_rows() >= 3,
        Duration::from_secs(240),
        "task 3 to run and write some points",
        &cluster,
    );
    stdout(
        slurm(&cluster, "scancel")
            .arg(format!("{job}_3"))
            .output()
            .expect("scancel"),
        "scancel",
    );
    wait_for(
        || {
            slurm(&cluster, "squeue")
                .args(["-h", "-j", &job])
                .output()
                .is_ok_and(|o| o.stdout.is_empty())
        },
        Duration::from_secs(300),
        "the rest of the array to finish",
        &cluster,
    );
    let refused = merge(&work);
    assert!(
        !refused.status.success(),
        "a merge with shard 3 cancelled must fail"
    );
    let message = String::from_utf8_lossy(&refused.stderr);
    assert!(
        message.contains('3'),
        "the merge names the missing shard: {message}"
    );
    let again = submit(&cluster, &work, &["--wait", "--array=3"]);
    let log = std::fs::read_to_string(work.join(format!("slurm-{again}_3.out"))).expect("log");
    // "swept 50 points (C computed, R resumed) in ...": the points written before the cancel are resumed.
    let counts: Vec<u64> = log
        .split_once("swept 50 points (")
        .and_then(|(_, rest)| rest.split_once(" resumed)"))
        .map(|(counts, _)| {
            counts
                .split(" computed, ")
                .map(|n| n.parse().expect("a count"))
                .collect()
        })
        .unwrap_or_else(|| panic!("no summary in the resubmitted task's output: {log}"));
    assert!(
        counts.len() == 2 && counts[1] >= 2 && counts[0] + counts[1] == 50,
        "the resubmitted task resumes the points written before the cancel: {log}"
    );
    ok(merge(&work));
    assert!(
        results(&work.join("sweeps/k-lambda")) == expected,
        "the merge after a cancelled and resubmitted task differs from the one-machine sweep"
    );
}
