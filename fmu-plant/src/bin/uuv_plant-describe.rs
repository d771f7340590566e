//! Writes the plant FMU's modelDescription.xml and documentation page into a directory.
use fmi2_cs::Fmi2Model;

fn main() -> std::io::Result<()> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| ".".into());
    fmi2_cs::generated::write_fmu_files(uuv_plant::UuvPlant::description(), dir.as_ref())
}
