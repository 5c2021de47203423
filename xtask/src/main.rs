//! Project automation, run as `cargo xtask <task>`:
//!
//! - `ci`: format check, clippy with warnings as errors, the tests, the docs, and `tidy`.
//! - `tidy`: the architecture invariants of ARCHITECTURE.md, checked from the manifests.
//! - `reproduce`: regenerate the README's seed comparison (tables and figures) by running the
//!   `touchdown` command itself.
//! - `bench`: the criterion benchmarks and the SciPy baseline, written to BENCHMARKS.md.

mod bench;
mod reproduce;
mod tidy;

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

fn main() -> Result<()> {
    let task = std::env::args().nth(1).unwrap_or_default();
    let root = workspace_root();
    match task.as_str() {
        "ci" => ci(&root),
        "tidy" => tidy::check(&root),
        "reproduce" => reproduce::run(&root),
        "bench" => bench::run(&root),
        _ => bail!("usage: cargo xtask <ci | tidy | reproduce | bench>"),
    }
}

/// The workspace root: the parent of this package's manifest folder.
fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map(Path::to_path_buf).unwrap_or(here)
}

/// Run a command in `dir`, failing on a non-zero exit.
fn cargo(dir: &Path, args: &[&str]) -> Result<()> {
    eprintln!("xtask: cargo {}", args.join(" "));
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(args)
        .current_dir(dir)
        .status()
        .with_context(|| format!("cannot run cargo {}", args.join(" ")))?;
    if !status.success() {
        bail!("cargo {} failed ({status})", args.join(" "));
    }
    Ok(())
}

fn ci(root: &Path) -> Result<()> {
    tidy::check(root)?;
    cargo(root, &["fmt", "--all", "--", "--check"])?;
    cargo(
        root,
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ],
    )?;
    cargo(root, &["test", "--workspace"])?;
    // Rustdoc warnings (broken links, missing docs) fail the docs build.
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["doc", "--workspace", "--no-deps"])
        .env("RUSTDOCFLAGS", "-D warnings")
        .current_dir(root)
        .status()
        .context("cannot run cargo doc")?;
    if !status.success() {
        bail!("cargo doc failed ({status})");
    }
    eprintln!("xtask: ci passed");
    Ok(())
}
