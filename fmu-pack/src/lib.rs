//! Packs an FMI 2.0 FMU: `modelDescription.xml`, `binaries/linux64/<id>.so` and (optionally)
//! `documentation/index.html` into a zip with forward-slash paths, deflate compression and
//! fixed timestamps/permissions, so the same inputs always give the same bytes.

use quick_xml::events::Event;
use std::fmt;
use std::io::{Seek, Write};
use std::path::Path;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// What goes into the .fmu.
pub struct FmuInputs<'a> {
    pub model_description: &'a [u8],
    pub binary: &'a [u8],
    pub identifier: &'a str,
    pub documentation: Option<&'a [u8]>,
}

/// A packaging error.
#[derive(Debug)]
pub struct PackError(pub String);

impl fmt::Display for PackError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PackError {}

fn e(msg: impl Into<String>) -> PackError {
    PackError(msg.into())
}

/// The `modelIdentifier` of the `<CoSimulation>` element of a model description.
pub fn co_simulation_model_identifier(xml: &[u8]) -> Result<String, PackError> {
    let mut r = quick_xml::Reader::from_reader(xml);
    let mut buf = Vec::new();
    let mut root_seen = false;
    loop {
        match r.read_event_into(&mut buf) {
            Ok(Event::Start(el) | Event::Empty(el)) => {
                let name = el.name();
                if !root_seen {
                    if name.as_ref() != b"fmiModelDescription" {
                        return Err(e("the XML root element is not <fmiModelDescription>"));
                    }
                    root_seen = true;
                } else if name.as_ref() == b"CoSimulation" {
                    for a in el.attributes() {
                        let a =
                            a.map_err(|x| e(format!("bad attribute in <CoSimulation>: {x}")))?;
                        if a.key.as_ref() == b"modelIdentifier" {
                            let v = a
                                .unescape_value()
                                .map_err(|x| e(format!("bad modelIdentifier: {x}")))?;
                            return Ok(v.into_owned());
                        }
                    }
                    return Err(e("<CoSimulation> has no modelIdentifier"));
                }
            }
            Ok(Event::Eof) => return Err(e("no <CoSimulation> element in the model description")),
            Err(x) => return Err(e(format!("model description is not well-formed XML: {x}"))),
            _ => {}
        }
        buf.clear();
    }
}

/// Check the inputs and write the .fmu to `out`.
pub fn write_fmu<W: Write + Seek>(inputs: &FmuInputs<'_>, out: W) -> Result<W, PackError> {
    let id = inputs.identifier;
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Err(e(format!("--identifier {id:?} is not a C identifier")));
    }
    let xml_id = co_simulation_model_identifier(inputs.model_description)?;
    if xml_id != id {
        return Err(e(format!(
            "the model description's CoSimulation modelIdentifier is {xml_id:?}, not {id:?}"
        )));
    }
    if !inputs.binary.starts_with(b"\x7fELF") {
        return Err(e("the binary is not an ELF shared library"));
    }
    let mut z = ZipWriter::new(out);
    // 1980-01-01 00:00:00, the zip epoch: reproducible archives.
    let base = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default());
    let mut add = |path: &str, data: &[u8], mode: u32| -> Result<(), PackError> {
        z.start_file(path, base.unix_permissions(mode))
            .map_err(|x| e(format!("zip: {x}")))?;
        z.write_all(data).map_err(|x| e(format!("zip: {x}")))
    };
    add("modelDescription.xml", inputs.model_description, 0o644)?;
    add(&format!("binaries/linux64/{id}.so"), inputs.binary, 0o755)?;
    if let Some(doc) = inputs.documentation {
        add("documentation/index.html", doc, 0o644)?;
    }
    z.finish().map_err(|x| e(format!("zip: {x}")))
}

/// Read the files, pack, and write `output` (creating its directory).
pub fn pack_files(
    model_description: &Path,
    binary: &Path,
    identifier: &str,
    documentation: Option<&Path>,
    output: &Path,
) -> Result<(), PackError> {
    let read = |p: &Path| std::fs::read(p).map_err(|x| e(format!("{}: {x}", p.display())));
    let md = read(model_description)?;
    let bin = read(binary)?;
    let doc = documentation.map(read).transpose()?;
    let mut buf = std::io::Cursor::new(Vec::new());
    write_fmu(
        &FmuInputs {
            model_description: &md,
            binary: &bin,
            identifier,
            documentation: doc.as_deref(),
        },
        &mut buf,
    )?;
    if let Some(dir) = output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|x| e(format!("{}: {x}", dir.display())))?;
    }
    std::fs::write(output, buf.into_inner()).map_err(|x| e(format!("{}: {x}", output.display())))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Cursor, Read};

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{x}">
  <CoSimulation modelIdentifier="my_model" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables/>
  <ModelStructure/>
</fmiModelDescription>
"#;
    const ELF: &[u8] = b"\x7fELF fake shared library";

    fn pack(id: &str, doc: Option<&[u8]>) -> Result<Vec<u8>, PackError> {
        let inputs = FmuInputs {
            model_description: XML.as_bytes(),
            binary: ELF,
            identifier: id,
            documentation: doc,
        };
        Ok(write_fmu(&inputs, Cursor::new(Vec::new()))?.into_inner())
    }

    #[test]
    fn produced_zip_has_the_fmu_layout() {
        let bytes = pack("my_model", Some(b"<html></html>")).unwrap();
        let mut z = zip::ZipArchive::new(Cursor::new(&bytes)).unwrap();
        let names: Vec<String> = (0..z.len())
            .map(|i| z.by_index(i).unwrap().name().unwrap().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/my_model.so",
                "documentation/index.html"
            ]
        );
        let mut s = String::new();
        z.by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut s)
            .unwrap();
        assert_eq!(s, XML);
        let mut b = Vec::new();
        let mut f = z.by_name("binaries/linux64/my_model.so").unwrap();
        assert_eq!(f.compression(), CompressionMethod::Deflated);
        assert_eq!(f.unix_mode().map(|m| m & 0o777), Some(0o755));
        assert_eq!(f.last_modified(), Some(DateTime::default()));
        f.read_to_end(&mut b).unwrap();
        assert_eq!(b, ELF);
        // deterministic
        assert_eq!(bytes, pack("my_model", Some(b"<html></html>")).unwrap());
        // documentation optional
        let z = zip::ZipArchive::new(Cursor::new(pack("my_model", None).unwrap())).unwrap();
        assert_eq!(z.len(), 2);
    }

    #[test]
    fn rejections() {
        assert!(pack("other", None).unwrap_err().0.contains("not \"other\""));
        assert!(pack("a-b", None).unwrap_err().0.contains("C identifier"));
        let bad = FmuInputs {
            model_description: XML.as_bytes(),
            binary: b"MZ",
            identifier: "my_model",
            documentation: None,
        };
        assert!(
            write_fmu(&bad, Cursor::new(Vec::new()))
                .unwrap_err()
                .0
                .contains("ELF")
        );
        assert!(co_simulation_model_identifier(b"<a/>").is_err());
        assert!(co_simulation_model_identifier(b"<fmiModelDescription><ModelExchange modelIdentifier=\"x\"/></fmiModelDescription>").is_err());
        assert!(
            co_simulation_model_identifier(
                b"<fmiModelDescription><CoSimulation/></fmiModelDescription>"
            )
            .is_err()
        );
    }
}
