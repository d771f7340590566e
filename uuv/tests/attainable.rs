//! docs/MODEL.md, "What the thrusters can hold": its table is what
//! `uuv::thrusters::attainable::capability_table` computes (the example `attainable` prints it).

#[test]
fn the_documented_capability_table_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/MODEL.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let (begin, end) = (
        "<!-- BEGIN capability table -->\n",
        "<!-- END capability table -->",
    );
    let table = uuv::thrusters::attainable::capability_table().unwrap();
    let start = doc.find(begin).expect("BEGIN marker") + begin.len();
    let stop = doc.find(end).expect("END marker");
    if std::env::var_os("UPDATE_MODEL_DESCRIPTION").is_some() {
        let updated = format!("{}{table}{}", &doc[..start], &doc[stop..]);
        std::fs::write(&path, updated).unwrap();
        return;
    }
    assert_eq!(
        &doc[start..stop],
        table,
        "docs/MODEL.md's capability table is stale: regenerate it with \
         UPDATE_MODEL_DESCRIPTION=1 cargo test -p uuv --test attainable"
    );
    // What the text says of it: every single failure of the Heavy leaves the demand
    // attainable.
    let heavy: Vec<&str> = table
        .lines()
        .filter(|l| l.starts_with("| Heavy |"))
        .collect();
    assert_eq!(heavy.len(), 9);
    assert!(
        heavy.iter().all(|l| l.ends_with("| yes | yes |")),
        "{table}"
    );
}
