//! The paper's closed loop (FTDSMC and PD, 100 s at 1 ms) gives the same bits on
//! every platform the FMUs carry binaries for. The same master, `paper-loop`
//! (tests/src/bin/paper-loop.rs), built for Windows and for aarch64 Linux by
//! `scripts/cross-hosts`, loads the packaged `.fmu` files -- the binaries users get -- and
//! runs them: the win64 / x86_64-windows DLLs under wine, the aarch64-linux libraries under
//! qemu-aarch64. Their fingerprints, one per simulated second and one of the whole run
//! ([`uuv::sim::TrajectoryHash`]), must equal those of the native linux64 run, which must in
//! turn equal the plain-Rust library's run.
//!
//! These tests need wine, qemu-user and the cross-built hosts, which `scripts/test` installs
//! and builds (`scripts/cross-hosts`) before running them: `cargo test --test platforms --
//! --ignored`.

use std::path::{Path, PathBuf};
use std::process::Command;

use uuv::sim::{SimConfig, simulate, trajectory_hash};
use uuv_fmu_tests::fmi3::fmu3_path;
use uuv_fmu_tests::{SOURCE_DIRS, controller, fmu_path, newest_file_under, plant, workspace_root};

/// What a `paper-loop` run printed, or why it failed.
fn output(mut cmd: Command, what: &str) -> String {
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{what}: {}\nstdout (last lines): {}\nstderr: {}",
        out.status,
        stdout.lines().rev().take(3).collect::<Vec<_>>().join(" | "),
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The FMU files of FMI `version` (2 or 3): plant, controller.
fn fmus(version: u8) -> [PathBuf; 2] {
    match version {
        2 => [fmu_path(plant::ID), fmu_path(controller::ID)],
        _ => [fmu3_path(plant::ID), fmu3_path(controller::ID)],
    }
}

/// The native run's output, checked against the library: its last line is the fingerprint
/// of `uuv::sim::simulate` of the same scenario.
fn native(version: u8, law: &str) -> String {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_paper-loop"));
    cmd.arg(version.to_string()).args(fmus(version)).arg(law);
    let out = output(cmd, &format!("linux64 FMI {version}.0 {law}"));
    let config = match law {
        "ftdsmc" => SimConfig::paper_ftdsmc(),
        _ => SimConfig::paper_pd(),
    };
    let library = trajectory_hash(&simulate(&config).expect("the paper run").samples);
    assert_eq!(
        out.lines().last(),
        Some(format!("run {} {library:016x}", config.steps() + 1).as_str()),
        "linux64 FMI {version}.0 {law}: the FMUs' run differs from the library's"
    );
    out
}

/// `other` printed exactly what `reference` did; otherwise the first simulated second whose
/// fingerprint differs.
fn assert_same_bits(platform: &str, reference: &str, other: &str) {
    if other == reference {
        return;
    }
    let first = reference
        .lines()
        .zip(other.lines())
        .find(|(a, b)| a != b)
        .map_or("(a missing line)".to_string(), |(a, b)| {
            format!("linux64 `{a}`, {platform} `{b}`")
        });
    panic!("{platform} differs from linux64 from its first differing line on: {first}");
}

/// The cross-built `paper-loop` for `triple`, refused when missing or older than its sources.
fn cross_host(triple: &str, file: &str) -> PathBuf {
    let exe = workspace_root()
        .join("target/cross")
        .join(triple)
        .join("cross-host")
        .join(file);
    let built = std::fs::metadata(&exe)
        .and_then(|m| m.modified())
        .unwrap_or_else(|e| panic!("{}: {e}: run scripts/cross-hosts", exe.display()));
    let dirs: Vec<&str> = SOURCE_DIRS
        .into_iter()
        .chain(["tests/src", "fmu-host/src"])
        .collect();
    if let Some((src, changed)) = newest_file_under(&dirs)
        && changed > built
    {
        panic!(
            "{} is older than {}: run scripts/cross-hosts",
            exe.display(),
            src.display()
        );
    }
    exe
}

/// `path` as the Windows path wine maps it to (drive Z: is the Unix root).
fn wine_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

/// The first of `candidates` that exists or is found on PATH.
fn program(candidates: &[&str]) -> PathBuf {
    let path = std::env::var_os("PATH").unwrap_or_default();
    candidates
        .iter()
        .flat_map(|c| {
            let direct = (c.contains('/')).then(|| PathBuf::from(c));
            let found = std::env::split_paths(&path).map(move |d| d.join(c));
            direct.into_iter().chain(found)
        })
        .find(|p| p.is_file())
        .unwrap_or_else(|| panic!("none of {candidates:?} found: run scripts/cross-hosts"))
}

const LAWS: [&str; 2] = ["ftdsmc", "pd"];

#[test]
#[ignore = "needs wine and scripts/cross-hosts; scripts/test runs it"]
fn win64_dlls_under_wine_give_the_linux64_bits() {
    let host = cross_host("x86_64-pc-windows-gnu", "paper-loop.exe");
    let wine = program(&["/usr/lib/wine/wine64", "wine64", "wine"]);
    let prefix = workspace_root().join("target/wine");
    assert!(
        prefix.join("system.reg").is_file(),
        "no wine prefix at {}: run scripts/cross-hosts",
        prefix.display()
    );
    for version in [2, 3] {
        for law in LAWS {
            let reference = native(version, law);
            let mut cmd = Command::new(&wine);
            cmd.arg(&host)
                .arg(version.to_string())
                .args(fmus(version).map(|f| wine_path(&f)))
                .arg(law)
                .env("WINEPREFIX", &prefix)
                .env("WINEDEBUG", "-all")
                .env("WINEDLLOVERRIDES", "mscoree,mshtml=");
            let platform = format!("win64 FMI {version}.0 {law} under wine");
            assert_same_bits(&platform, &reference, &output(cmd, &platform));
            eprintln!("{platform}: {}", reference.lines().last().unwrap_or(""));
        }
    }
}

/// FMI 3.0 only: FMI 2.0 has no platform folder for aarch64 Linux.
#[test]
#[ignore = "needs qemu-user and scripts/cross-hosts; scripts/test runs it"]
fn aarch64_libraries_under_qemu_give_the_linux64_bits() {
    let host = cross_host("aarch64-unknown-linux-gnu", "paper-loop");
    let qemu = program(&["qemu-aarch64"]);
    let sysroot = Path::new("/usr/aarch64-linux-gnu");
    assert!(
        sysroot.join("lib").is_dir(),
        "no aarch64 glibc at {}: install libc6-arm64-cross (scripts/cross-hosts does)",
        sysroot.display()
    );
    // The two emulated runs take the longest of these tests: in parallel.
    std::thread::scope(|scope| {
        for law in LAWS {
            let (host, qemu) = (&host, &qemu);
            scope.spawn(move || {
                let reference = native(3, law);
                let mut cmd = Command::new(qemu);
                cmd.arg("-L")
                    .arg(sysroot)
                    .arg(host)
                    .arg("3")
                    .args(fmus(3))
                    .arg(law);
                let platform = format!("aarch64 FMI 3.0 {law} under qemu");
                assert_same_bits(&platform, &reference, &output(cmd, &platform));
                eprintln!("{platform}: {}", reference.lines().last().unwrap_or(""));
            });
        }
    });
}
