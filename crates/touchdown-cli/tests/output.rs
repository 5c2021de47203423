//! Crash-safe, exclusive output: a folder replaced as a whole, concurrent writers, write
//! failures and kills while writing, a closed or full stdout.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::*;

#[test]
fn a_command_replaces_the_whole_folder_and_leaves_no_stale_files() {
    let dir = scratch("stale");
    let out = dir.join("out");
    assert!(touchdown(&["compare", "--out", s(&out)]).status.success());
    assert!(out.join("compare.json").exists() && out.join("history-1.csv").exists());
    assert!(touchdown(&["run", "--out", s(&out)]).status.success());
    let names: Vec<String> = snapshot(&out).into_keys().collect();
    assert_eq!(
        names,
        [
            ".touchdown-output",
            "displacements.svg",
            "forces.svg",
            "history.csv",
            "load-stroke.svg",
            "summary.json",
            "velocities.svg"
        ]
    );
    assert!(leftovers(&dir, ".out.staging-").is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn concurrent_writers_never_mix_and_exactly_one_succeeds() {
    let dir = scratch("race");
    // Long enough (12 s of landing) that the two runs of a trial always overlap.
    let a = landing_file(&dir, "a.toml", 3.0, 12.0);
    let b = landing_file(&dir, "b.toml", 3.2, 12.0);
    // What each writes alone.
    for (file, reference) in [(&a, "ref-a"), (&b, "ref-b")] {
        assert!(
            touchdown(&["run", s(file), "--out", s(&dir.join(reference))])
                .status
                .success()
        );
    }
    let (ref_a, ref_b) = (snapshot(&dir.join("ref-a")), snapshot(&dir.join("ref-b")));
    let out = dir.join("out");
    for trial in 0..20 {
        let spawn = |file: &Path| {
            Command::new(EXE)
                .args(["run", s(file), "--out", s(&out)])
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (first, second) = if trial % 2 == 0 { (&a, &b) } else { (&b, &a) };
        let one = spawn(first);
        let two = spawn(second);
        let results = [
            one.wait_with_output().unwrap(),
            two.wait_with_output().unwrap(),
        ];
        let ok: Vec<bool> = results.iter().map(|o| o.status.success()).collect();
        assert_eq!(
            ok.iter().filter(|&&x| x).count(),
            1,
            "trial {trial}: {ok:?}"
        );
        let loser = results.iter().find(|o| !o.status.success()).unwrap();
        assert_eq!(loser.status.code(), Some(2));
        assert_eq!(
            String::from_utf8_lossy(&loser.stderr),
            format!(
                "touchdown: {} is being written by another touchdown command; wait for it or \
                 choose another --out\n",
                out.display()
            )
        );
        let winner_is_first = ok[0];
        let want = if winner_is_first == (first == &a) {
            &ref_a
        } else {
            &ref_b
        };
        assert!(
            snapshot(&out) == *want,
            "trial {trial}: the folder is not the winner's"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_write_failure_leaves_the_previous_results_byte_identical() {
    let dir = scratch("full");
    let out = dir.join("out");
    let old = landing_file(&dir, "old.toml", 3.0, 1.0);
    let new = landing_file(&dir, "new.toml", 3.2, 1.0);
    assert!(
        touchdown(&["run", s(&old), "--out", s(&out)])
            .status
            .success()
    );
    let before = snapshot(&out);
    // A file size limit makes a write fail part way (SIGXFSZ ignored: the write returns
    // EFBIG), at a different file and offset for each limit [512-byte blocks].
    for blocks in [0, 1, 7, 40, 150, 300] {
        let o = Command::new("sh")
            .arg("-c")
            .arg(format!(
                "trap '' XFSZ; ulimit -f {blocks}; exec \"$0\" run \"$1\" --out \"$2\""
            ))
            .args([EXE, s(&new), s(&out)])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "limit {blocks}");
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            stderr.starts_with(&format!("touchdown: cannot write {}/", out.display()))
                && stderr.ends_with(&format!(
                    ": File too large (os error 27); {} is unchanged\n",
                    out.display()
                )),
            "{stderr}"
        );
        assert!(
            snapshot(&out) == before,
            "limit {blocks}: the old results changed"
        );
        assert!(
            leftovers(&dir, ".out.staging-").is_empty(),
            "limit {blocks}"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_kill_while_writing_leaves_the_old_or_the_new_results_whole() {
    let dir = scratch("kill");
    let out = dir.join("out");
    let old = landing_file(&dir, "old.toml", 3.0, 3.0);
    let new = landing_file(&dir, "new.toml", 3.2, 3.0);
    assert!(
        touchdown(&["run", s(&new), "--out", s(&dir.join("ref-new"))])
            .status
            .success()
    );
    let after = snapshot(&dir.join("ref-new"));
    assert!(
        touchdown(&["run", s(&old), "--out", s(&out)])
            .status
            .success()
    );
    let before = snapshot(&out);
    // How long a run takes, to spread the kills over it.
    let start = Instant::now();
    assert!(
        touchdown(&["run", s(&new), "--out", s(&dir.join("timing"))])
            .status
            .success()
    );
    let span = start.elapsed().as_micros() as u64;
    for trial in 0..16u64 {
        let mut child = Command::new(EXE)
            .args(["run", s(&new), "--out", s(&out)])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Spread over the run by a fixed pseudo-random sequence.
        let at = (trial * 7919 % 16 + 1) * span / 17;
        std::thread::sleep(Duration::from_micros(at));
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        let now = snapshot(&out);
        assert!(
            now == before || now == after,
            "trial {trial}: a mixed folder"
        );
        if now == after {
            // Put the old results back for the next trial.
            assert!(
                touchdown(&["run", s(&old), "--out", s(&out)])
                    .status
                    .success()
            );
        }
    }
    // The next run clears what the killed ones left.
    assert!(
        touchdown(&["run", s(&new), "--out", s(&out)])
            .status
            .success()
    );
    assert!(snapshot(&out) == after);
    assert!(leftovers(&dir, ".out.staging-").is_empty());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_closed_stdout_ends_quietly_and_a_full_or_read_only_one_is_an_error() {
    let dir = scratch("stdout");
    for args in [vec!["scenario"], vec!["run", "--out", s(&dir.join("o"))]] {
        let mut child = Command::new(EXE)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader is gone before anything is written
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        // Only the run's warnings, which go to stderr after the table.
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(
            stderr.lines().all(|l| l.starts_with("warning (")),
            "{args:?}: {stderr}"
        );
        let full = std::fs::File::create("/dev/full").unwrap();
        let o = Command::new(EXE).args(&args).stdout(full).output().unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&o.stderr),
            "touchdown: cannot write to stdout: No space left on device (os error 28)\n"
        );
        // `touchdown scenario 1</dev/null`: a stdout open for reading takes nothing.
        let read_only = std::fs::File::open("/dev/null").unwrap();
        let o = Command::new(EXE)
            .args(&args)
            .stdout(read_only)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        assert_eq!(
            String::from_utf8_lossy(&o.stderr),
            "touchdown: cannot write to stdout: it is open for reading only\n"
        );
    }
    // The run's files were written before its table was printed.
    assert!(dir.join("o/summary.json").exists());
    let _ = std::fs::remove_dir_all(dir);
}
