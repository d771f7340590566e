//! The parts of modelDescription.xml that FMI 2.0 and FMI 3.0 write alike (unit
//! definitions, log categories, the default experiment), as serde structs for the front ends'
//! XML writers, and the content-derived token (GUID / instantiation token).

use super::{ModelDescription, fmt_f64};
use serde::Serialize;
use std::collections::BTreeSet;

/// Namespace of the name-based (v5) UUIDs used as GUIDs and instantiation tokens: fixed, so
/// the token is a pure function of the XML content.
const TOKEN_NAMESPACE: uuid::Uuid =
    uuid::Uuid::from_u128(0x6f1c_2b0e_6a3d_4f5e_9c1a_2d7e_8b4f_a001);

/// The placeholder a writer renders in place of the token before hashing.
pub const TOKEN_PLACEHOLDER: &str = "{00000000-0000-0000-0000-000000000000}";

/// Renders the XML twice: once with [`TOKEN_PLACEHOLDER`] to derive the token (a UUID v5 of
/// that content, `{xxxxxxxx-...}`), then with the token. Returns `(xml, token)`.
pub fn with_content_token(render: impl Fn(&str) -> String) -> (String, String) {
    let placeholder = render(TOKEN_PLACEHOLDER);
    let uuid = uuid::Uuid::new_v5(&TOKEN_NAMESPACE, placeholder.as_bytes());
    let token = format!("{{{}}}", uuid.hyphenated());
    (render(&token), token)
}

impl ModelDescription {
    /// `<UnitDefinitions>` with every unit a variable uses (`None` if none).
    pub fn unit_definitions_xml(&self) -> Option<UnitDefinitions> {
        let used: BTreeSet<&str> = self.variables.iter().filter_map(|v| v.unit()).collect();
        (!used.is_empty()).then(|| UnitDefinitions {
            unit: used
                .iter()
                .map(|&n| {
                    let b = self.unit_base(n);
                    let nz = |x: i32| (x != 0).then_some(x);
                    Unit {
                        name: n.to_owned(),
                        base_unit: BaseUnitXml {
                            kg: nz(b.kg),
                            m: nz(b.m),
                            s: nz(b.s),
                            a: nz(b.a),
                            k: nz(b.k),
                            mol: nz(b.mol),
                            cd: nz(b.cd),
                            rad: nz(b.rad),
                            factor: (b.factor != 1.0).then(|| fmt_f64(b.factor)),
                        },
                    }
                })
                .collect(),
        })
    }

    /// `<LogCategories>`; `status_prefix` ("fmi2", "fmi3") names the statuses in the
    /// standard categories' descriptions.
    pub fn log_categories_xml(&self, status_prefix: &str) -> LogCategories {
        LogCategories {
            category: self
                .log_categories
                .iter()
                .map(|(n, d)| Category {
                    name: n.clone(),
                    description: d.replace("status fmi2", &format!("status {status_prefix}")),
                })
                .collect(),
        }
    }

    /// `<DefaultExperiment>`.
    pub fn default_experiment_xml(&self) -> Option<DefaultExperimentXml> {
        self.default_experiment.map(|e| DefaultExperimentXml {
            start_time: fmt_f64(e.start_time),
            stop_time: fmt_f64(e.stop_time),
            step_size: fmt_f64(e.step_size),
        })
    }
}

#[derive(Serialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit")]
    pub unit: Vec<Unit>,
}

#[derive(Serialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit")]
    pub base_unit: BaseUnitXml,
}

#[derive(Serialize)]
pub struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    pub kg: Option<i32>,
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    pub m: Option<i32>,
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    pub s: Option<i32>,
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    pub a: Option<i32>,
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    pub k: Option<i32>,
    #[serde(rename = "@mol", skip_serializing_if = "Option::is_none")]
    pub mol: Option<i32>,
    #[serde(rename = "@cd", skip_serializing_if = "Option::is_none")]
    pub cd: Option<i32>,
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    pub rad: Option<i32>,
    #[serde(rename = "@factor", skip_serializing_if = "Option::is_none")]
    pub factor: Option<String>,
}

#[derive(Serialize)]
pub struct LogCategories {
    #[serde(rename = "Category")]
    pub category: Vec<Category>,
}

#[derive(Serialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
}

#[derive(Serialize)]
pub struct DefaultExperimentXml {
    #[serde(rename = "@startTime")]
    pub start_time: String,
    #[serde(rename = "@stopTime")]
    pub stop_time: String,
    #[serde(rename = "@stepSize")]
    pub step_size: String,
}
