//! The paper scenario for both controllers: prints the metrics as JSON.
//!
//!     cargo run --release -p uuv --example paper [-- --t-end 100 --h 0.001 --csv <dir>]
//!
//! With `--csv <dir>` it also writes `<dir>/ftdsmc.csv` and `<dir>/pd.csv`.

use std::path::PathBuf;

use uuv::sim::{SimConfig, simulate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut t_end = 100.0;
    let mut h = 1e-3;
    let mut csv_dir: Option<PathBuf> = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or(format!("{arg} needs a value"));
        match arg.as_str() {
            "--t-end" => t_end = value()?.parse()?,
            "--h" => h = value()?.parse()?,
            "--csv" => csv_dir = Some(value()?.into()),
            "--help" | "-h" => {
                println!("usage: paper [--t-end S] [--h S] [--csv DIR]");
                return Ok(());
            }
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let mut report = serde_json::Map::new();
    for (name, mut config) in [
        ("ftdsmc", SimConfig::paper_ftdsmc()),
        ("pd", SimConfig::paper_pd()),
    ] {
        config.t_end = t_end;
        config.h = h;
        let result = simulate(&config)?;
        if let Some(dir) = &csv_dir {
            std::fs::create_dir_all(dir)?;
            std::fs::write(dir.join(format!("{name}.csv")), result.to_csv())?;
        }
        report.insert(name.into(), serde_json::to_value(result.metrics())?);
    }
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
