//! The model description as documentation: the FMU's `documentation/index.html` and the
//! Markdown tables of docs/VARIABLES.md.

use super::{Kind, ModelDescription, VarType};

/// How a front end names a variable in the variable tables of docs/VARIABLES.md and of its
/// documentation page: (type, first vr, element count, base name) -> the cell.
pub type DocName = fn(VarType, u32, u32, &str) -> String;

impl ModelDescription {
    /// A self-contained HTML documentation page (for the .fmu's `documentation/index.html`)
    /// of the FMU that `standard` (e.g. "FMI 2.0") exports with `token_label` (e.g. "GUID")
    /// `token`. The variables are listed one row per scalar, or, with `arrays`, one row per
    /// variable of a version that writes vectors as arrays, named by `arrays`.
    pub fn to_html(
        &self,
        standard: &str,
        token_label: &str,
        token: &str,
        arrays: Option<DocName>,
    ) -> String {
        let e = html_escape;
        let mut s = String::new();
        s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        s.push_str(&format!("<title>{}</title>\n", e(&self.model_name)));
        s.push_str("<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #999;padding:0.2em 0.5em;text-align:left}</style>\n</head>\n<body>\n");
        s.push_str(&format!(
            "<h1>{}</h1>\n<p>{}</p>\n",
            e(&self.model_name),
            e(&self.description)
        ));
        s.push_str("<ul>\n");
        s.push_str(&format!(
            "<li>{} Co-Simulation, model identifier <code>{}</code></li>\n",
            e(standard),
            e(&self.identifier)
        ));
        s.push_str(&format!(
            "<li>{} <code>{}</code></li>\n",
            e(token_label),
            e(token)
        ));
        if let Some(a) = &self.author {
            s.push_str(&format!("<li>Author: {}</li>\n", e(a)));
        }
        if let Some(v) = &self.version {
            s.push_str(&format!("<li>Version: {}</li>\n", e(v)));
        }
        if let Some(x) = self.default_experiment {
            s.push_str(&format!(
                "<li>Default experiment: start {} s, stop {} s, step {} s</li>\n",
                x.start_time, x.stop_time, x.step_size
            ));
        }
        if let Some(l) = &self.license {
            s.push_str(&format!("<li>Licence: {}</li>\n", e(l)));
        }
        s.push_str("</ul>\n");
        for sec in &self.doc_sections {
            s.push_str(&format!("<h2>{}</h2>\n", e(&sec.title)));
            let mut in_list = false;
            for p in &sec.paragraphs {
                let bullet = p.strip_prefix("- ");
                if bullet.is_some() != in_list {
                    s.push_str(if in_list { "</ul>\n" } else { "<ul>\n" });
                    in_list = !in_list;
                }
                match bullet {
                    Some(b) => s.push_str(&format!("<li>{}</li>\n", inline_code(&e(b)))),
                    None => s.push_str(&format!("<p>{}</p>\n", inline_code(&e(p)))),
                }
            }
            if in_list {
                s.push_str("</ul>\n");
            }
        }
        match arrays {
            None => {
                s.push_str("<h2>Variables</h2>\n<table>\n<tr><th>Name</th><th>Causality</th><th>Type</th><th>Unit</th><th>Start</th><th>Min</th><th>Max</th><th>Description</th></tr>\n");
                for row in self.rows() {
                    s.push_str("<tr>");
                    for (i, c) in row.iter().enumerate() {
                        if i == 0 {
                            s.push_str(&format!("<td><code>{}</code></td>", e(c)));
                        } else {
                            s.push_str(&format!("<td>{}</td>", e(c)));
                        }
                    }
                    s.push_str("</tr>\n");
                }
            }
            Some(name) => {
                s.push_str("<h2>Variables</h2>\n<p>Vectors are arrays, elements indexed surge/x, sway/y, heave/z, pitch/theta, yaw/psi; units, start values and bounds are listed per element where they differ.</p>\n<table>\n<tr><th>Name</th><th>Causality</th><th>Unit</th><th>Start</th><th>Min</th><th>Max</th><th>Description</th></tr>\n");
                for row in self.summary_rows(&[("Name", name)]) {
                    s.push_str("<tr>");
                    for c in &row {
                        s.push_str(&format!("<td>{}</td>", inline_code(&e(c))));
                    }
                    s.push_str("</tr>\n");
                }
            }
        }
        s.push_str("</table>\n<h2>Log categories</h2>\n<table>\n<tr><th>Category</th><th>Description</th></tr>\n");
        for (n, d) in &self.log_categories {
            s.push_str(&format!(
                "<tr><td><code>{}</code></td><td>{}</td></tr>\n",
                e(n),
                e(d)
            ));
        }
        s.push_str("</table>\n</body>\n</html>\n");
        s
    }

    /// A Markdown table of the variables, one row per scalar.
    pub fn to_markdown_table(&self) -> String {
        let mut s = String::from(
            "| Name | Causality | Type | Unit | Start | Min | Max | Description |\n|---|---|---|---|---|---|---|---|\n",
        );
        for row in self.rows() {
            s.push('|');
            for (i, c) in row.iter().enumerate() {
                let c = c.replace('|', "\\|");
                if i == 0 {
                    s.push_str(&format!(" `{c}` |"));
                } else {
                    s.push_str(&format!(" {c} |"));
                }
            }
            s.push('\n');
        }
        s
    }

    /// The variable table of docs/VARIABLES.md: one row per variable of the FMU's interface, each vector
    /// `x[1]..x[n]` folded into one row (units listed once each, equal start/min/max shown
    /// once and differing ones as a list, the descriptions' common part). The first columns
    /// are the names under each FMI version: `names` gives, per version, its column title and
    /// how it names (type, first vr, element count, base name) -- see
    /// `fmi2_export::doc_name` and `fmi3_export::doc_name`.
    pub fn to_markdown_summary(&self, names: &[(&str, DocName)]) -> String {
        let mut s = String::from("|");
        for (title, _) in names {
            s.push_str(&format!(" {title} |"));
        }
        s.push_str(" Causality | Unit | Start | Min | Max | Description |\n|");
        s.push_str(&"---|".repeat(names.len() + 6));
        s.push('\n');
        for cells in self.summary_rows(names) {
            s.push('|');
            for c in cells {
                s.push_str(&format!(" {} |", c.replace('|', "\\|")));
            }
            s.push('\n');
        }
        s
    }

    /// The rows of [`Self::to_markdown_summary`]: the name cells, then causality, unit,
    /// start, min, max and description.
    fn summary_rows(&self, names: &[(&str, DocName)]) -> Vec<Vec<String>> {
        fn fold(values: Vec<&str>) -> String {
            if values.iter().all(|v| *v == values[0]) {
                values[0].to_owned()
            } else {
                format!("[{}]", values.join(", "))
            }
        }
        let rows = self.rows();
        let mut out = Vec::new();
        let mut i = 0;
        while i < rows.len() {
            let v = &self.variables[i];
            let array = (v.var_type() == VarType::Real)
                .then(|| self.array_starting_at(v.vr))
                .flatten();
            let (n, base) = match array {
                Some(a) => (a.len as usize, a.name.as_str()),
                None => (1, v.name()),
            };
            let group = &rows[i..i + n];
            let mut units: Vec<&str> = Vec::new();
            for r in group {
                if !units.contains(&r[3].as_str()) {
                    units.push(&r[3]);
                }
            }
            let column = |c: usize| fold(group.iter().map(|r| r[c].as_str()).collect());
            let mut common = group[0][7].clone();
            for r in &group[1..] {
                let k = common
                    .chars()
                    .zip(r[7].chars())
                    .take_while(|(a, b)| a == b)
                    .count();
                common = common.chars().take(k).collect();
            }
            let common = if n > 1 {
                common.trim_end_matches([',', ' ', ';', ':']).to_owned()
            } else {
                common
            };
            let mut cells: Vec<String> = names
                .iter()
                .map(|(_, name)| name(v.var_type(), v.vr, n as u32, base))
                .collect();
            cells.extend([
                group[0][1].clone(),
                units.join(", "),
                column(4),
                column(5),
                column(6),
                common,
            ]);
            out.push(cells);
            i += n;
        }
        out
    }

    fn rows(&self) -> Vec<[String; 8]> {
        self.variables
            .iter()
            .map(|v| {
                let positive = matches!(v.kind, Kind::Real { positive: true, .. });
                let min = if positive {
                    Some("> 0".to_owned())
                } else {
                    v.min_string()
                };
                [
                    v.name.clone(),
                    v.causality.as_str().to_owned(),
                    v.var_type().as_str().to_owned(),
                    v.unit().unwrap_or("").to_owned(),
                    v.start_string().unwrap_or_default(),
                    min.unwrap_or_default(),
                    v.max_string().unwrap_or_default(),
                    v.description.clone(),
                ]
            })
            .collect()
    }
}

/// `a` in backquotes -> <code>a</code> (an unpaired backquote stays as it is).
fn inline_code(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut parts = s.split('`');
    out.push_str(parts.next().unwrap_or_default());
    let rest: Vec<&str> = parts.collect();
    let mut i = 0;
    while i < rest.len() {
        if i + 1 < rest.len() {
            out.push_str(&format!("<code>{}</code>{}", rest[i], rest[i + 1]));
        } else {
            out.push('`');
            out.push_str(rest[i]);
        }
        i += 2;
    }
    out
}

fn html_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            _ => o.push(c),
        }
    }
    o
}
