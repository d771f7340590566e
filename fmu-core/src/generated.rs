//! Keeping generated files honest: the committed copies of a model description (and the
//! variable tables of docs/VARIABLES.md) must equal what the code generates. A test calls these; with the
//! environment variable `UPDATE_MODEL_DESCRIPTION` set it rewrites the files instead.

use std::path::Path;

const UPDATE: &str = "UPDATE_MODEL_DESCRIPTION";

/// Writes what an FMU archive carries besides its binary: `modelDescription.xml` and the
/// documentation page `index.html`, into `dir` (each front end renders them).
pub fn write_fmu_files(xml: &str, html: &str, dir: &Path) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join("modelDescription.xml"), xml)?;
    std::fs::write(dir.join("index.html"), html)
}

/// Checks that the file at `path` holds exactly `content` (or writes it when updating).
pub fn check_file(path: &Path, content: &str) -> Result<(), String> {
    if std::env::var_os(UPDATE).is_some() {
        std::fs::write(path, content).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    if committed == content {
        Ok(())
    } else {
        Err(format!(
            "{} differs from what the code generates: regenerate it with {UPDATE}=1 cargo test",
            path.display()
        ))
    }
}

/// The committed copies of an FMU's interface, generated from its variable table: under the
/// repository `root`, `modelDescription/<id>.xml` (FMI 2.0) and `modelDescription/fmi3/<id>.xml`
/// hold `fmi2_xml` and `fmi3_xml`, and the section `<id> variables` of `docs/VARIABLES.md`
/// holds `variables_table` (or all are rewritten when updating). Every FMU crate's test calls it.
pub fn check_committed(
    root: &Path,
    id: &str,
    fmi2_xml: &str,
    fmi3_xml: &str,
    variables_table: &str,
) -> Result<(), String> {
    let dir = root.join("modelDescription");
    check_file(&dir.join(format!("{id}.xml")), fmi2_xml)?;
    check_file(&dir.join("fmi3").join(format!("{id}.xml")), fmi3_xml)?;
    check_section(
        &root.join("docs").join("VARIABLES.md"),
        &format!("{id} variables"),
        variables_table,
    )
}

/// Checks that the text between the lines `<!-- BEGIN {marker} -->` and `<!-- END {marker} -->`
/// of the file at `path` is exactly `content` (or replaces it when updating).
pub fn check_section(path: &Path, marker: &str, content: &str) -> Result<(), String> {
    check_section_with(path, marker, content, UPDATE)
}

/// [`check_section`] with another environment variable for updating (`update_var` set:
/// replace the section instead of comparing it).
pub fn check_section_with(
    path: &Path,
    marker: &str,
    content: &str,
    update_var: &str,
) -> Result<(), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let (begin, end) = (
        format!("<!-- BEGIN {marker} -->\n"),
        format!("<!-- END {marker} -->"),
    );
    let start = text
        .find(&begin)
        .ok_or(format!("{}: no line {begin}", path.display()))?
        + begin.len();
    let stop = start
        + text[start..]
            .find(&end)
            .ok_or(format!("{}: no line {end}", path.display()))?;
    if std::env::var_os(update_var).is_some() {
        let updated = format!("{}{content}{}", &text[..start], &text[stop..]);
        std::fs::write(path, updated).map_err(|e| format!("{}: {e}", path.display()))?;
    } else if text[start..stop] != *content {
        return Err(format!(
            "{}: the section {marker} differs from what the code generates: regenerate it with \
             {update_var}=1 cargo test",
            path.display()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_check_finds_drift() {
        let dir = std::env::temp_dir().join(format!("fmi2cs-generated-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("doc.md");
        std::fs::write(&path, "a\n<!-- BEGIN x -->\nold\n<!-- END x -->\nb\n").unwrap();
        assert!(check_section(&path, "x", "old\n").is_ok());
        assert!(check_section(&path, "x", "new\n").is_err());
        assert!(check_section(&path, "y", "old\n").is_err());
        assert!(check_file(&path, "something else").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
