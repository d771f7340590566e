//! The binaries inside the packaged FMUs are the ones users get. Each `.fmu` holds
//! exactly its platforms' binaries (FMI 2.0: linux64, win64; FMI 3.0: x86_64-linux,
//! aarch64-linux, x86_64-windows); a Linux binary needs at most GLIBC_2.17 (the manylinux2014
//! baseline) and only glibc's own libraries; a Windows DLL imports only DLLs that Windows
//! ships; no binary carries debug info, a build path or the test hook. The test build
//! (`target/fmu-test/`) does carry the hook, so that check is not vacuous.

use fmu_host::workspace::{fmu_path, fmu_test_path, fmu3_path, fmu3_test_path, workspace_root};
use object::elf;
use object::read::elf::{ElfFile64, FileHeader};
use object::read::pe::PeFile64;
use object::{Architecture, Object, ObjectSection};
use std::io::Read;
use std::path::{Path, PathBuf};
use uuv_fmu_tests::{PANIC_ON_STEP_INSTANCE_NAME, controller, plant, thrusters};

const IDS: [&str; 3] = [plant::ID, controller::ID, thrusters::ID];

/// The newest glibc symbol version a Linux binary may need.
const GLIBC_BASELINE: (u32, u32) = (2, 17);

/// The libraries of glibc itself (a Linux binary may need these only).
const GLIBC_LIBRARIES: [&str; 7] = [
    "libc.so.6",
    "libm.so.6",
    "libdl.so.2",
    "libpthread.so.0",
    "librt.so.1",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
];

/// DLLs that Windows itself ships (compared case-insensitively); `api-ms-win-*` (the API
/// sets, the UCRT's among them) are allowed by prefix.
const WINDOWS_SYSTEM_DLLS: [&str; 11] = [
    "kernel32.dll",
    "kernelbase.dll",
    "ntdll.dll",
    "advapi32.dll",
    "user32.dll",
    "ws2_32.dll",
    "userenv.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "ucrtbase.dll",
    "secur32.dll",
];

/// Where a binary runs.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Platform {
    LinuxX86_64,
    LinuxAarch64,
    WindowsX86_64,
}

/// The binaries folders of an FMI 2.0 or FMI 3.0 `.fmu`, with their platform.
fn folders(fmi3: bool) -> &'static [(&'static str, Platform)] {
    if fmi3 {
        &[
            ("aarch64-linux", Platform::LinuxAarch64),
            ("x86_64-linux", Platform::LinuxX86_64),
            ("x86_64-windows", Platform::WindowsX86_64),
        ]
    } else {
        &[
            ("linux64", Platform::LinuxX86_64),
            ("win64", Platform::WindowsX86_64),
        ]
    }
}

fn file_name(id: &str, p: Platform) -> String {
    match p {
        Platform::WindowsX86_64 => format!("{id}.dll"),
        _ => format!("{id}.so"),
    }
}

/// Every entry of a zip, by name.
fn entries(fmu: &Path) -> Vec<(String, Vec<u8>)> {
    let f = std::fs::File::open(fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    let mut z = zip::ZipArchive::new(f).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()));
    (0..z.len())
        .map(|i| {
            let mut e = z.by_index(i).unwrap();
            let name = e.name().unwrap().into_owned();
            let mut data = Vec::new();
            e.read_to_end(&mut data).unwrap();
            (name, data)
        })
        .collect()
}

/// The user FMUs: `(path, is FMI 3.0, model identifier)`.
fn user_fmus() -> Vec<(PathBuf, bool, &'static str)> {
    IDS.iter()
        .flat_map(|id| [(fmu_path(id), false, *id), (fmu3_path(id), true, *id)])
        .collect()
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    !needle.is_empty() && haystack.windows(needle.len()).any(|w| w == needle)
}

/// The paths that must not appear in a user binary: this checkout, $CARGO_HOME, home
/// directories.
fn build_paths() -> Vec<String> {
    let mut v = vec![
        workspace_root().display().to_string(),
        "/root/".to_owned(),
        "/home/".to_owned(),
    ];
    let cargo_home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")));
    if let Some(h) = cargo_home {
        v.push(h.display().to_string());
    }
    v
}

/// `GLIBC_x.y` as `(x, y)` (a third component, as in 2.3.4, is ignored: it is older).
fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let mut it = name.strip_prefix("GLIBC_")?.split('.');
    Some((it.next()?.parse().ok()?, it.next()?.parse().ok()?))
}

/// The problems of a Linux binary: the machine, the libraries it needs, its glibc versions.
fn linux_problems(data: &[u8], want: Architecture) -> Vec<String> {
    let mut out = Vec::new();
    let file = ElfFile64::<object::Endianness>::parse(data).expect("an ELF64 file");
    if file.architecture() != want {
        out.push(format!("machine {:?}, not {want:?}", file.architecture()));
    }
    let endian = file.endian();
    let sections = file.elf_header().sections(endian, data).unwrap();
    let dynamic = sections.dynamic_table(endian, data).unwrap();
    let mut needed = Vec::new();
    for d in &dynamic {
        if d.tag == elf::DT_NEEDED {
            needed.push(String::from_utf8_lossy(dynamic.string(d).unwrap()).into_owned());
        }
    }
    assert!(
        needed.iter().any(|n| n == "libc.so.6"),
        "no libc? {needed:?}"
    );
    for n in &needed {
        if !GLIBC_LIBRARIES.contains(&n.as_str()) {
            out.push(format!("needs {n}, a library outside glibc"));
        }
    }
    let (mut needs, link) = sections
        .gnu_verneed(endian, data)
        .unwrap()
        .expect("a .gnu.version_r section");
    let strings = sections.strings(endian, data, link).unwrap();
    let mut versions = 0;
    while let Some((need, mut aux)) = needs.next().unwrap() {
        let lib = String::from_utf8_lossy(need.file(endian, strings).unwrap()).into_owned();
        while let Some(a) = aux.next().unwrap() {
            let v = String::from_utf8_lossy(a.name(endian, strings).unwrap()).into_owned();
            versions += 1;
            match glibc_version(&v) {
                Some(x) if x > GLIBC_BASELINE => {
                    out.push(format!("needs {lib} {v}, newer than GLIBC_2.17"))
                }
                Some(_) => {}
                None => out.push(format!("needs {lib} {v}, not a GLIBC_* version")),
            }
        }
    }
    assert!(versions > 0, "no symbol versions at all?");
    // debug sections (a stripped binary still names its sections in .shstrtab)
    for s in sections.iter() {
        let name = sections.section_name(endian, s).unwrap_or_default();
        if name.starts_with(b".debug") || name.starts_with(b".zdebug") {
            out.push(format!("carries {}", String::from_utf8_lossy(name)));
        }
    }
    out
}

/// The problems of a Windows DLL: the machine, the DLLs it imports, debug sections.
fn windows_problems(data: &[u8]) -> Vec<String> {
    let mut out = Vec::new();
    let file = PeFile64::parse(data).expect("a PE32+ file");
    if file.architecture() != Architecture::X86_64 {
        out.push(format!("machine {:?}, not X86_64", file.architecture()));
    }
    let table = file.import_table().unwrap().expect("an import table");
    let mut dlls = Vec::new();
    let mut descriptors = table.descriptors().unwrap();
    while let Some(d) = descriptors.next().unwrap() {
        let name = table.name(d.name.get(object::LittleEndian)).unwrap();
        dlls.push(String::from_utf8_lossy(name).into_owned());
    }
    assert!(
        dlls.iter().any(|d| d.eq_ignore_ascii_case("kernel32.dll")),
        "no KERNEL32? {dlls:?}"
    );
    for d in &dlls {
        let l = d.to_ascii_lowercase();
        if !(l.starts_with("api-ms-win-") || WINDOWS_SYSTEM_DLLS.contains(&l.as_str())) {
            out.push(format!("imports {d}, not a DLL that Windows ships"));
        }
    }
    if file.delay_load_import_table().unwrap().is_some() {
        out.push("has delay-load imports".into());
    }
    for s in file.sections() {
        let name = s.name().unwrap_or_default();
        if name.starts_with(".debug") || name.starts_with(".zdebug") {
            out.push(format!("carries {name}"));
        }
    }
    out
}

/// The problems every user binary is checked for, whatever its format.
fn common_problems(data: &[u8]) -> Vec<String> {
    let mut out = Vec::new();
    // The scan sees the binary's strings (else the checks below would pass on anything).
    assert!(contains(data, b"fmi2DoStep") && contains(data, b"fmi3DoStep"));
    for p in build_paths() {
        if contains(data, p.as_bytes()) {
            out.push(format!("carries the build path {p:?}"));
        }
    }
    if contains(data, PANIC_ON_STEP_INSTANCE_NAME.as_bytes()) {
        out.push(format!(
            "carries the test hook {PANIC_ON_STEP_INSTANCE_NAME:?}"
        ));
    }
    out
}

fn binary_problems(data: &[u8], p: Platform) -> Vec<String> {
    let mut out = match p {
        Platform::LinuxX86_64 => linux_problems(data, Architecture::X86_64),
        Platform::LinuxAarch64 => linux_problems(data, Architecture::Aarch64),
        Platform::WindowsX86_64 => windows_problems(data),
    };
    out.extend(common_problems(data));
    out
}

#[test]
fn each_fmu_holds_exactly_its_platforms_binaries() {
    for (fmu, fmi3, id) in user_fmus() {
        let names: Vec<String> = entries(&fmu).into_iter().map(|(n, _)| n).collect();
        let mut want = vec![
            "modelDescription.xml".to_owned(),
            "documentation/index.html".to_owned(),
        ];
        for &(folder, p) in folders(fmi3) {
            want.push(format!("binaries/{folder}/{}", file_name(id, p)));
        }
        let mut got = names.clone();
        got.sort();
        want.sort();
        assert_eq!(got, want, "{}", fmu.display());
    }
    for id in IDS {
        for (fmu, folder) in [
            (fmu_test_path(id), "linux64"),
            (fmu3_test_path(id), "x86_64-linux"),
        ] {
            let bins: Vec<String> = entries(&fmu)
                .into_iter()
                .map(|(n, _)| n)
                .filter(|n| n.starts_with("binaries/"))
                .collect();
            assert_eq!(
                bins,
                [format!("binaries/{folder}/{id}.so")],
                "{}",
                fmu.display()
            );
        }
    }
}

#[test]
fn user_binaries_load_on_old_glibc_and_plain_windows_and_carry_nothing_of_the_build() {
    let mut problems = Vec::new();
    let mut checked = 0;
    for (fmu, fmi3, id) in user_fmus() {
        let files = entries(&fmu);
        for &(folder, p) in folders(fmi3) {
            let name = format!("binaries/{folder}/{}", file_name(id, p));
            let Some((_, data)) = files.iter().find(|(n, _)| *n == name) else {
                problems.push(format!("{}: no {name}", fmu.display()));
                continue;
            };
            checked += 1;
            for m in binary_problems(data, p) {
                problems.push(format!("{}!{name}: {m}", fmu.display()));
            }
        }
    }
    assert_eq!(
        checked,
        5 * IDS.len(),
        "{} FMUs x (2 FMI 2.0 + 3 FMI 3.0 binaries)",
        IDS.len()
    );
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_test_build_carries_the_hook_so_the_check_is_not_vacuous() {
    for id in IDS {
        for fmu in [fmu_test_path(id), fmu3_test_path(id)] {
            let files = entries(&fmu);
            let (name, data) = files
                .iter()
                .find(|(n, _)| n.starts_with("binaries/"))
                .expect("a binary");
            let problems = common_problems(data);
            assert!(
                problems.iter().any(|p| p.contains("test hook")),
                "{}!{name}: the test build has no test hook ({problems:?})",
                fmu.display()
            );
        }
    }
}
