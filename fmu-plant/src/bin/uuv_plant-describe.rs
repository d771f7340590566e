//! Writes the plant FMU's modelDescription.xml and documentation page into a directory.
fn main() -> std::io::Result<()> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| ".".into());
    uuv_plant::write_description(std::path::Path::new(&dir))
}
