//! `fmu-pack --model-description <xml> --binary <libX.so> --identifier <modelIdentifier>
//!  [--documentation <index.html>] [--output target/fmu/<id>.fmu]`

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: fmu-pack --model-description <modelDescription.xml> --binary <libX.so> \
--identifier <modelIdentifier> [--documentation <index.html>] [--output <path.fmu>]\n\
(default output: target/fmu/<modelIdentifier>.fmu)";

fn main() -> ExitCode {
    let mut md = None;
    let mut bin = None;
    let mut id = None;
    let mut doc = None;
    let mut out = None;
    let mut args = std::env::args_os().skip(1);
    while let Some(a) = args.next() {
        let slot = match a.to_str() {
            Some("--model-description") => &mut md,
            Some("--binary") => &mut bin,
            Some("--identifier") => &mut id,
            Some("--documentation") => &mut doc,
            Some("--output") => &mut out,
            Some("-h" | "--help") => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            _ => {
                eprintln!("fmu-pack: unexpected argument {a:?}\n{USAGE}");
                return ExitCode::from(2);
            }
        };
        let Some(v) = args.next() else {
            eprintln!("fmu-pack: {a:?} needs a value\n{USAGE}");
            return ExitCode::from(2);
        };
        *slot = Some(v);
    }
    let (Some(md), Some(bin), Some(id)) = (md, bin, id) else {
        eprintln!("fmu-pack: --model-description, --binary and --identifier are required\n{USAGE}");
        return ExitCode::from(2);
    };
    let Some(id) = id.to_str().map(str::to_owned) else {
        eprintln!("fmu-pack: --identifier is not UTF-8");
        return ExitCode::from(2);
    };
    let out = out
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(format!("target/fmu/{id}.fmu")));
    let doc = doc.map(PathBuf::from);
    match fmu_pack::pack_files(
        &PathBuf::from(md),
        &PathBuf::from(bin),
        &id,
        doc.as_deref(),
        &out,
    ) {
        Ok(()) => {
            println!("{}", out.display());
            ExitCode::SUCCESS
        }
        Err(err) => {
            eprintln!("fmu-pack: {err}");
            ExitCode::FAILURE
        }
    }
}
