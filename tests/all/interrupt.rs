//! SIGINT during `flightlin sweep ... --out FILE`: the
//! sweep stops, removes its temporary file and exits with a non-zero
//! status and a message; the directory then holds the complete output or
//! nothing, never half a file nor a temporary file.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn listing(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .expect("readable")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn sigint_leaves_the_complete_output_or_none() {
    let dir = std::env::temp_dir().join(format!("flightlin-sigint-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let out = dir.join("big.csv");
    let (speeds, alts) = (2000usize, 1000usize);
    let mut child = Command::new(env!("CARGO_BIN_EXE_flightlin"))
        .args([
            "sweep",
            concat!(env!("CARGO_MANIFEST_DIR"), "/aircraft/trainer.toml"),
            "--speed",
            &format!("35:90:{speeds}"),
            "--altitude",
            &format!("0:4000:{alts}"),
            "--out",
            out.to_str().expect("utf-8 path"),
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    // wait until the sweep is writing its temporary file
    let t0 = Instant::now();
    loop {
        if listing(&dir).iter().any(|n| n.contains(".tmp-")) {
            break;
        }
        if let Ok(Some(_)) = child.try_wait() {
            break;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the sweep did not start"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(200));
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let o = child.wait_with_output().expect("the sweep ends");
    let err = String::from_utf8_lossy(&o.stderr);
    let files = listing(&dir);
    assert!(
        !files.iter().any(|n| n.contains(".tmp-")),
        "a temporary file was left: {files:?}"
    );
    match o.status.code() {
        Some(0) => {
            // finished before the signal: the whole file
            let text = std::fs::read_to_string(&out).expect("complete output");
            assert_eq!(text.lines().count(), 1 + speeds * alts);
        }
        code => {
            assert!(files.is_empty(), "interrupted, yet files remain: {files:?}");
            // 128 + SIGINT, as a shell reports an interrupted command
            assert_eq!(code, Some(130), "stderr: {err}");
            assert!(err.contains("interrupted (SIGINT)"), "{err}");
            assert!(err.contains("big.csv"), "{err}");
            assert!(o.stdout.is_empty());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
