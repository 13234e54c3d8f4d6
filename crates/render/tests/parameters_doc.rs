//! docs/parameters.md's table of parameters is the parameter table
//! (`ssdo_render::settings::PARAMS`) written out: a key, meaning, unit,
//! range or default that differs fails here. `UPDATE_DOCS=1 cargo test
//! --release -p ssdo-render --test parameters_doc` rewrites the table in
//! place instead.

use std::path::PathBuf;

use ssdo_render::settings::PARAMS;
use ssdo_render::settings::table::{Kind, Param, Value};

const BEGIN: &str = "<!-- BEGIN parameter table: written from crates/render/src/settings/mod.rs; \
                     UPDATE_DOCS=1 cargo test --release -p ssdo-render --test parameters_doc \
                     rewrites it -->";
const END: &str = "<!-- END parameter table -->";

fn doc_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/parameters.md")
}

fn code(s: &str) -> String {
    format!("`{s}`")
}

fn accepted(p: &Param) -> String {
    match (p.kind, p.range) {
        (Kind::Bool, _) => "`true`, `false`".into(),
        (Kind::Enum(names), _) => names.iter().map(|n| code(n)).collect::<Vec<_>>().join(", "),
        (_, Some(r)) => r.to_string(),
        (_, None) => panic!("{}: a number without a range", p.key),
    }
}

fn default(p: &Param) -> String {
    match p.default_value() {
        Value::Name(n) => code(n),
        v => v.to_string(),
    }
}

/// The table as docs/parameters.md shows it.
fn table() -> String {
    let mut t =
        String::from("| name | meaning | unit | range | default |\n|---|---|---|---|---|\n");
    for p in PARAMS {
        t += &format!(
            "| {} | {} | {} | {} | {} |\n",
            code(p.key),
            p.meaning.replace('|', "\\|"),
            p.unit,
            accepted(p),
            default(p)
        );
    }
    t
}

#[test]
fn the_documented_parameters_are_the_table() {
    let path = doc_path();
    let doc = std::fs::read_to_string(&path).expect("docs/parameters.md is readable");
    let (Some(b), Some(e)) = (doc.find(BEGIN), doc.find(END)) else {
        panic!("docs/parameters.md lacks the lines\n{BEGIN}\n{END}");
    };
    assert!(b < e, "the table's end marker comes before its start");
    let start = b + BEGIN.len() + 1;
    let written = &doc[start.min(e)..e];
    let expected = table();
    if written == expected {
        return;
    }
    if std::env::var_os("UPDATE_DOCS").is_some_and(|v| v == "1") {
        let updated = format!("{}{expected}{}", &doc[..start], &doc[e..]);
        std::fs::write(&path, updated).expect("docs/parameters.md is writable");
        eprintln!("rewrote the table of {}", path.display());
        return;
    }
    let differing: Vec<String> = written
        .lines()
        .zip(expected.lines())
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("  doc:   {a}\n  table: {b}"))
        .collect();
    panic!(
        "docs/parameters.md's table differs from the parameter table \
         ({} rows written, {} in the table):\n{}\n\
         rerun with UPDATE_DOCS=1 to rewrite it",
        written.lines().count(),
        expected.lines().count(),
        differing.join("\n")
    );
}
