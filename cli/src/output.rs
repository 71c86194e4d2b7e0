//! Outputs: all in memory, then temporary files, then renames (proofs/cli.md §3); and stdout,
//! which is part of the output.

use std::fs;
use std::io::{self, Write};
use std::path::{Path as FsPath, PathBuf};

use anyhow::anyhow;

use crate::error::{Failure, other};

/// Writes `text` to stdout; a closed or full stdout is an "other" failure.
pub(crate) fn print(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| other(anyhow!("cannot write to stdout: {e}")))
}

/// Whether stdout can take the output (proofs/cli.md §2). A closed fd 1 is not an error to
/// Rust's standard library: at start-up it opens /dev/null read-write in its place, and writes
/// then succeed. That descriptor is recognised on Linux by its target and its access mode (a
/// shell's `> /dev/null` opens it write-only).
pub(crate) fn stdout_closed() -> bool {
    let target = fs::read_link("/proc/self/fd/1");
    let flags = fs::read_to_string("/proc/self/fdinfo/1");
    match (target, flags) {
        (Ok(target), Ok(info)) => {
            let mode = info
                .lines()
                .find_map(|l| l.strip_prefix("flags:"))
                .and_then(|f| u32::from_str_radix(f.trim(), 8).ok());
            // O_ACCMODE = 3, O_RDWR = 2.
            target == FsPath::new("/dev/null") && mode.is_some_and(|m| m & 3 == 2)
        }
        _ => false,
    }
}

/// One output file: its name in the output directory and its bytes.
pub(crate) struct Output {
    pub(crate) name: String,
    pub(crate) bytes: Vec<u8>,
}

pub(crate) fn output(name: &str, text: String) -> Output {
    Output {
        name: name.to_owned(),
        bytes: text.into_bytes(),
    }
}

/// The directories `create_dir_all(dir)` would create, deepest first.
pub(crate) fn missing_dirs(dir: &FsPath) -> Vec<PathBuf> {
    dir.ancestors()
        .take_while(|d| !d.as_os_str().is_empty() && fs::symlink_metadata(d).is_err())
        .map(FsPath::to_path_buf)
        .collect()
}

/// Writes every output to a temporary file `.NAME.PID.tmp` in `dir` (created if need be), then
/// writes `summary` to stdout, and only when all of that succeeded renames each file onto
/// `NAME`. On a failure before the renames every temporary file is removed, the directories it
/// created are removed again, and no file named `NAME` is touched (proofs/cli.md §3).
pub(crate) fn write_outputs(
    dir: &FsPath,
    outputs: &[Output],
    summary: &str,
) -> Result<(), Failure> {
    let fail = |what: String, e: io::Error| other(anyhow!("{what}: {e}"));
    let created = missing_dirs(dir);
    let remove_created = || {
        for d in &created {
            let _ = fs::remove_dir(d);
        }
    };
    fs::create_dir_all(dir).map_err(|e| {
        remove_created();
        fail(
            format!("cannot create output directory {}", dir.display()),
            e,
        )
    })?;
    let pid = std::process::id();
    let mut written: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(outputs.len());
    let cleanup = |written: &[(PathBuf, PathBuf)]| {
        for (tmp, _) in written {
            let _ = fs::remove_file(tmp);
        }
        remove_created();
    };
    for o in outputs {
        let tmp = dir.join(format!(".{}.{pid}.tmp", o.name));
        let dest = dir.join(&o.name);
        written.push((tmp.clone(), dest.clone()));
        let result = (|| -> io::Result<()> {
            let mut f = fs::File::create(&tmp)?;
            f.write_all(&o.bytes)?;
            f.sync_all()
        })();
        if let Err(e) = result {
            cleanup(&written);
            return Err(fail(format!("cannot write {}", tmp.display()), e));
        }
    }
    // stdout is part of the output: the summary is written before any file is replaced.
    if let Err(e) = print(summary) {
        cleanup(&written);
        return Err(e);
    }
    // A directory in the way would make its rename fail after others succeeded: check first.
    if let Some((_, dest)) = written.iter().find(|(_, dest)| dest.is_dir()) {
        cleanup(&written);
        return Err(other(anyhow!(
            "cannot write {}: a directory is in the way",
            dest.display()
        )));
    }
    for (k, (tmp, dest)) in written.iter().enumerate() {
        if let Err(e) = fs::rename(tmp, dest) {
            for (tmp, _) in &written[k..] {
                let _ = fs::remove_file(tmp);
            }
            let done: Vec<&str> = outputs[..k].iter().map(|o| o.name.as_str()).collect();
            return Err(fail(
                format!(
                    "cannot move {} onto {} (already replaced: [{}])",
                    tmp.display(),
                    dest.display(),
                    done.join(", ")
                ),
                e,
            ));
        }
    }
    // Make the renames durable where the platform can sync a directory (best effort).
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
    Ok(())
}
