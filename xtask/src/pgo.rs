//! `cargo xtask pgo [--portable]`: the `touchdown` command built for speed on this machine.
//!
//! A profile-guided build (LLVM's instrumentation profiles, `rustc -Cprofile-generate` then
//! `-Cprofile-use`) for the CPU it is built on (`-Ctarget-cpu=native`; `--portable` keeps the
//! generic x86-64 target, for a cluster of other CPUs). The profile is trained on the embedded
//! default landing and latin hypercubes of `benches/studies/` ([`TRAINING`]), not on the
//! bench's timed grid. Neither flag changes what a landing computes: Rust contracts
//! no floating-point operations, so the binary's results equal the standard build's to the bit
//! (the bench compares them).
//!
//! Needs `llvm-profdata` of the toolchain's LLVM: `rustup component add llvm-tools`.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

use crate::reproduce::{path, touchdown};

/// The toolchain's `llvm-profdata` (the `llvm-tools` component), if installed.
pub fn profdata_tool() -> Result<PathBuf> {
    let rustc = |arg: &str| -> Result<String> {
        let out = Command::new("rustc")
            .arg(arg)
            .output()
            .context("cannot run rustc")?;
        Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
    };
    let sysroot = rustc("--print=sysroot")?;
    let version = rustc("-vV")?;
    let host = version
        .lines()
        .find_map(|l| l.strip_prefix("host: "))
        .context("rustc -vV names no host")?;
    let tool = Path::new(&sysroot).join(format!("lib/rustlib/{host}/bin/llvm-profdata"));
    if !tool.exists() {
        bail!(
            "{} is missing: `rustup component add llvm-tools` installs it",
            tool.display()
        );
    }
    Ok(tool)
}

/// Build the profile-guided command under `target/pgo/`; its path.
pub fn build(root: &Path, portable: bool) -> Result<PathBuf> {
    let tool = profdata_tool()?;
    let work = root.join("target/pgo");
    let profiles = work.join("profiles");
    if profiles.exists() {
        fs::remove_dir_all(&profiles)?;
    }
    fs::create_dir_all(&profiles)?;
    let cpu = if portable {
        Vec::new()
    } else {
        vec!["-Ctarget-cpu=native".to_string()]
    };

    let mut generate = cpu.clone();
    generate.push(format!("-Cprofile-generate={}", path(&profiles)?));
    let trainer = build_with(root, &work.join("generate"), &generate)?;
    train(root, &trainer, &work.join("training"))?;

    let merged = work.join("merged.profdata");
    let mut raw: Vec<PathBuf> = fs::read_dir(&profiles)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()?;
    raw.retain(|p| p.extension().is_some_and(|e| e == "profraw"));
    if raw.is_empty() {
        bail!(
            "the instrumented runs wrote no profile to {}",
            profiles.display()
        );
    }
    let status = Command::new(&tool)
        .arg("merge")
        .arg("-o")
        .arg(&merged)
        .args(&raw)
        .status()
        .with_context(|| format!("cannot run {}", tool.display()))?;
    if !status.success() {
        bail!("llvm-profdata merge failed ({status})");
    }

    let mut apply = cpu;
    apply.push(format!("-Cprofile-use={}", path(&merged)?));
    let exe = build_with(root, &work.join("use"), &apply)?;
    let out = work.join("touchdown");
    fs::copy(&exe, &out).with_context(|| format!("copy {} to {}", exe.display(), out.display()))?;
    eprintln!("xtask: wrote {}", out.display());
    Ok(out)
}

/// `cargo build --release -p touchdown-cli` into `target_dir` with `flags` for rustc; the
/// command's path.
fn build_with(root: &Path, target_dir: &Path, flags: &[String]) -> Result<PathBuf> {
    eprintln!("xtask: cargo build --release (rustc {})", flags.join(" "));
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args([
            "build",
            "--release",
            "--quiet",
            "--package",
            "touchdown-cli",
        ])
        .arg("--target-dir")
        .arg(target_dir)
        .current_dir(root)
        // The encoded form takes precedence over RUSTFLAGS and any configured flags.
        .env("CARGO_ENCODED_RUSTFLAGS", flags.join("\u{1f}"))
        .env_remove("RUSTFLAGS")
        .status()
        .context("cannot run cargo build")?;
    if !status.success() {
        bail!("cargo build for the profile-guided command failed ({status})");
    }
    Ok(target_dir.join("release/touchdown"))
}

/// The studies of `benches/studies/` the profile is trained on: the default gear's, and the
/// gears with friction, a passive orifice, a table tyre, elastic stops and spin-up. The two
/// force-target gears take ten times the evaluations a landing, every one through the sampled
/// law, and would weigh the profile towards that law alone: trained on all five, the 100 x 100
/// grid of the default gear ran 6 % faster than the standard build, on these three 15 %
/// (the ten-tonne gear's study, left out, 8 %).
const TRAINING: [&str; 3] = ["default-gear", "orifice-gear", "spin-up-gear"];

/// The training runs: the embedded default landing and the [`TRAINING`] studies.
fn train(root: &Path, exe: &Path, dir: &Path) -> Result<()> {
    if dir.exists() {
        fs::remove_dir_all(dir)?;
    }
    fs::create_dir_all(dir)?;
    let mut runs = vec![vec![
        "run".to_string(),
        "--no-plots".into(),
        "--out".into(),
        path(&dir.join("default"))?.into(),
    ]];
    for name in TRAINING {
        let study = root.join(format!("benches/studies/{name}.toml"));
        runs.push(vec![
            "sweep".into(),
            path(&study)?.into(),
            "--quiet".into(),
            "--no-plots".into(),
            "--allow-failed".into(),
            "--out".into(),
            path(&dir.join(name))?.into(),
        ]);
    }
    for args in runs {
        eprintln!("xtask: training: touchdown {}", args.join(" "));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        touchdown(exe, &args)?;
    }
    Ok(())
}
