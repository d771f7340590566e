//! The static interface of a model: its variables, log categories and default experiment,
//! the builder that validates them, and what the core generates from them: the fast-path
//! check tables (`checks`), the documentation page and the tables of docs/VARIABLES.md (`docs`). Each front end
//! renders its own modelDescription.xml (and GUID or instantiation token) from this data.

use crate::units::{self, BaseUnit};
use crate::values::Values;

mod checks;
mod docs;
pub use docs::DocName;
mod validate;
mod vars;
mod vector;
pub use vars::{BooleanVar, IntegerVar, RealVar, StringVar};
pub mod xml_common;

pub(crate) use checks::Checks;

/// The FMI causality of a variable (the subset this layer supports).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    /// `causality="parameter" variability="fixed" initial="exact"`: settable only before
    /// `fmi2ExitInitializationMode`.
    Parameter,
    /// `causality="input" variability="continuous"` (discrete for Integer/Boolean/String),
    /// with a start value and no `initial` (not allowed for inputs); settable in instantiated, initialization and step-complete states.
    Input,
    /// `causality="output" variability="continuous" initial="calculated"`: never settable.
    Output,
    /// A constant: `causality="local" variability="constant" initial="exact"`, with a
    /// start value. Readable in every state in which gets are allowed, never settable
    /// (`fmi2Set*` answers `fmi2Error` naming it). Not part of `ModelStructure`.
    Constant,
}

impl Causality {
    /// The `variability` and `initial` attributes both FMI versions write for a variable of
    /// this causality (`real`: a Real/Float64, continuous rather than discrete); inputs get
    /// no `initial`.
    pub fn variability_and_initial(self, real: bool) -> (&'static str, Option<&'static str>) {
        let time_varying = if real { "continuous" } else { "discrete" };
        match self {
            Causality::Parameter => ("fixed", Some("exact")),
            Causality::Constant => ("constant", Some("exact")),
            Causality::Input => (time_varying, None),
            Causality::Output => (time_varying, Some("calculated")),
        }
    }
    /// The FMI `causality` attribute.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Constant => "local",
        }
    }
}

/// The FMI base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl VarType {
    /// The FMI type name (`Real`, `Integer`, `Boolean`, `String`).
    pub fn as_str(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
    /// Position in per-type tables (`Real` = 0, ..., `String` = 3).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The type and the type-specific attributes of a variable.
#[derive(Clone, Debug)]
pub enum Kind {
    Real {
        unit: Option<String>,
        start: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
        positive: bool,
    },
    Integer {
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        start: Option<bool>,
    },
    String {
        start: Option<String>,
    },
}

/// One variable of the model description (built with [`RealVar`], [`IntegerVar`],
/// [`BooleanVar`] or [`StringVar`]).
#[derive(Clone, Debug)]
pub struct Variable {
    pub(crate) name: String,
    pub(crate) vr: u32,
    pub(crate) description: String,
    pub(crate) causality: Causality,
    pub(crate) kind: Kind,
    pub(crate) depends_on: Vec<(VarType, u32)>,
    /// Real outputs only: the value reference of the continuous state this variable is the
    /// time derivative of (Model Exchange).
    pub(crate) derivative_of: Option<u32>,
    /// Real outputs only: this variable is an event indicator (Model Exchange).
    pub(crate) event_indicator: bool,
}

impl Variable {
    fn new(name: &str, vr: u32, description: &str, causality: Causality, kind: Kind) -> Self {
        Variable {
            name: name.to_owned(),
            vr,
            description: description.to_owned(),
            causality,
            kind,
            depends_on: Vec::new(),
            derivative_of: None,
            event_indicator: false,
        }
    }
    /// The variable's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Its value reference (dense per type from 0).
    pub fn value_reference(&self) -> u32 {
        self.vr
    }
    /// Its causality.
    pub fn causality(&self) -> Causality {
        self.causality
    }
    /// Its type.
    pub fn var_type(&self) -> VarType {
        match self.kind {
            Kind::Real { .. } => VarType::Real,
            Kind::Integer { .. } => VarType::Integer,
            Kind::Boolean { .. } => VarType::Boolean,
            Kind::String { .. } => VarType::String,
        }
    }
    /// Its description.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// Its type and type-specific attributes.
    pub fn kind(&self) -> &Kind {
        &self.kind
    }
    /// The inputs (and, in a Model Exchange description, the continuous states) an output
    /// depends on (type, vr).
    pub fn dependencies(&self) -> &[(VarType, u32)] {
        &self.depends_on
    }
    /// The Real value reference of the continuous state this variable is the derivative of.
    pub fn derivative_of(&self) -> Option<u32> {
        self.derivative_of
    }
    /// Whether this variable is an event indicator.
    pub fn is_event_indicator(&self) -> bool {
        self.event_indicator
    }
    /// Its unit (Real variables).
    pub fn unit(&self) -> Option<&str> {
        match &self.kind {
            Kind::Real { unit, .. } => unit.as_deref(),
            _ => None,
        }
    }
    /// Its start value as XML writes it.
    pub fn start_string(&self) -> Option<String> {
        match &self.kind {
            Kind::Real { start, .. } => start.map(fmt_f64),
            Kind::Integer { start, .. } => start.map(|x| x.to_string()),
            Kind::Boolean { start, .. } => start.map(|x| x.to_string()),
            Kind::String { start, .. } => start.clone(),
        }
    }
    /// Its `min` as XML writes it (the `positive()` bound is not a `min`).
    pub fn min_string(&self) -> Option<String> {
        match &self.kind {
            Kind::Real { min, .. } => min.map(fmt_f64),
            Kind::Integer { min, .. } => min.map(|x| x.to_string()),
            _ => None,
        }
    }
    /// Its `max` as XML writes it.
    pub fn max_string(&self) -> Option<String> {
        match &self.kind {
            Kind::Real { max, .. } => max.map(fmt_f64),
            Kind::Integer { max, .. } => max.map(|x| x.to_string()),
            _ => None,
        }
    }
}

/// Shortest representation that parses back to the same f64 (valid `xs:double`).
pub fn fmt_f64(x: f64) -> String {
    format!("{x:?}")
}

/// The log categories every FMU built with this layer declares (in this order), before the
/// model's own.
pub const STANDARD_LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Log events: initialization, termination, reset, state restore",
    ),
    ("logStatusWarning", "Log messages with status fmi2Warning"),
    ("logStatusDiscard", "Log messages with status fmi2Discard"),
    ("logStatusError", "Log messages with status fmi2Error"),
    ("logStatusFatal", "Log messages with status fmi2Fatal"),
    ("logAll", "Log all messages"),
];

/// The default experiment (`fmpy simulate` with no options uses it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// Builder for a [`ModelDescription`]; see [`ModelDescription::builder`].
#[derive(Clone, Debug)]
pub struct ModelDescriptionBuilder {
    identifier: String,
    model_name: Option<String>,
    description: String,
    author: Option<String>,
    version: Option<String>,
    copyright: Option<String>,
    license: Option<String>,
    variables: Vec<Variable>,
    log_categories: Vec<(String, String)>,
    default_experiment: Option<DefaultExperiment>,
    extra_units: Vec<(String, BaseUnit)>,
    doc_sections: Vec<DocSection>,
    arrays: Vec<Array>,
    model_exchange: bool,
    directional_derivatives: bool,
}

/// A vector of Real variables `name[1]` .. `name[len]` at consecutive value references,
/// declared with [`ModelDescriptionBuilder::real_vector`]: FMI 2.0 writes its elements as
/// scalars (structured naming), FMI 3.0 as one array variable.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Array {
    pub name: String,
    pub first_vr: u32,
    pub len: u32,
}

/// A section of the FMU's `documentation/index.html` (not part of the XML, so not of the
/// GUID): a title and paragraphs of plain text, where `code` in backquotes is set as code and
/// a paragraph starting with "- " is a bullet.
#[derive(Clone, Debug)]
struct DocSection {
    title: String,
    paragraphs: Vec<String>,
}

impl ModelDescriptionBuilder {
    /// `modelName` (defaults to the model identifier).
    pub fn model_name(mut self, s: &str) -> Self {
        self.model_name = Some(s.to_owned());
        self
    }
    /// `author`.
    pub fn author(mut self, s: &str) -> Self {
        self.author = Some(s.to_owned());
        self
    }
    /// `version` (of the model, not of FMI).
    pub fn version(mut self, s: &str) -> Self {
        self.version = Some(s.to_owned());
        self
    }
    /// `copyright`.
    pub fn copyright(mut self, s: &str) -> Self {
        self.copyright = Some(s.to_owned());
        self
    }
    /// `license`.
    pub fn license(mut self, s: &str) -> Self {
        self.license = Some(s.to_owned());
        self
    }
    /// Add a Real variable.
    pub fn real(mut self, v: RealVar) -> Self {
        self.variables.push(v.into());
        self
    }
    /// Add an Integer variable.
    pub fn integer(mut self, v: IntegerVar) -> Self {
        self.variables.push(v.into());
        self
    }
    /// Add a Boolean variable.
    pub fn boolean(mut self, v: BooleanVar) -> Self {
        self.variables.push(v.into());
        self
    }
    /// Add a String variable.
    pub fn string(mut self, v: StringVar) -> Self {
        self.variables.push(v.into());
        self
    }
    /// Add a model-specific log category (after [`STANDARD_LOG_CATEGORIES`]).
    pub fn log_category(mut self, name: &str, description: &str) -> Self {
        self.log_categories
            .push((name.to_owned(), description.to_owned()));
        self
    }
    /// `<DefaultExperiment startTime stopTime stepSize>`.
    pub fn default_experiment(mut self, start_time: f64, stop_time: f64, step_size: f64) -> Self {
        self.default_experiment = Some(DefaultExperiment {
            start_time,
            stop_time,
            step_size,
        });
        self
    }
    /// Add a section to the documentation page (see [`ModelDescription::to_html`]).
    pub fn doc_section(mut self, title: &str, paragraphs: &[&str]) -> Self {
        self.doc_sections.push(DocSection {
            title: title.to_owned(),
            paragraphs: paragraphs.iter().map(|p| (*p).to_owned()).collect(),
        });
        self
    }
    /// Export the model as Model Exchange too. Its continuous states are the Real outputs
    /// that other outputs are declared the derivative of ([`RealVar::derivative_of`]), in the
    /// order of those declarations; its event indicators the Real outputs declared
    /// [`RealVar::event_indicator`], in declaration order.
    pub fn model_exchange(mut self) -> Self {
        self.model_exchange = true;
        self
    }
    /// The model computes directional derivatives of its outputs (and derivatives) with
    /// respect to its inputs (and continuous states): `providesDirectionalDerivative(s)`.
    pub fn directional_derivatives(mut self) -> Self {
        self.directional_derivatives = true;
        self
    }
    /// Declare a unit that is not in the built-in catalogue.
    pub fn unit(mut self, name: &str, base: BaseUnit) -> Self {
        self.extra_units.push((name.to_owned(), base));
        self
    }

    /// Validate the table (the checks, one per rule and in a fixed order, are in
    /// `validate.rs`).
    ///
    /// # Panics
    /// With a message naming the problem if the table is wrong: duplicate or empty names,
    /// value references not dense per type, missing descriptions, parameters/inputs without
    /// start, outputs with a start, start outside min/max, unknown units, dependencies that
    /// are not inputs, inconsistent Model Exchange declarations (derivatives, event
    /// indicators), duplicate log categories, a nonsensical default experiment.
    pub fn build(self) -> ModelDescription {
        let validate::Validated { by_vr, states } = self
            .validate()
            .unwrap_or_else(|msg| panic!("model description `{}`: {msg}", self.identifier));
        let event_indicators = self
            .variables
            .iter()
            .filter(|v| v.event_indicator)
            .map(|v| v.vr)
            .collect();
        let mut md = ModelDescription {
            model_name: self
                .model_name
                .clone()
                .unwrap_or_else(|| self.identifier.clone()),
            identifier: self.identifier,
            description: self.description,
            author: self.author,
            version: self.version,
            copyright: self.copyright,
            license: self.license,
            variables: self.variables,
            log_categories: STANDARD_LOG_CATEGORIES
                .iter()
                .map(|(n, d)| ((*n).to_owned(), (*d).to_owned()))
                .chain(self.log_categories)
                .collect(),
            default_experiment: self.default_experiment,
            extra_units: self.extra_units,
            doc_sections: self.doc_sections,
            arrays: self.arrays,
            model_exchange: self.model_exchange,
            event_indicators,
            directional_derivatives: self.directional_derivatives,
            states,
            output_reals: Vec::new(),
            checks: Checks::default(),
            by_vr,
        };
        md.output_reals = md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.var_type() == VarType::Real)
            .map(|v| v.vr)
            .collect();
        md.checks = Checks::new(&md);
        md
    }
}

/// The validated static interface of a model.
#[derive(Clone, Debug)]
pub struct ModelDescription {
    identifier: String,
    model_name: String,
    description: String,
    author: Option<String>,
    version: Option<String>,
    copyright: Option<String>,
    license: Option<String>,
    variables: Vec<Variable>,
    log_categories: Vec<(String, String)>,
    default_experiment: Option<DefaultExperiment>,
    extra_units: Vec<(String, BaseUnit)>,
    doc_sections: Vec<DocSection>,
    arrays: Vec<Array>,
    /// The model is also exported as Model Exchange.
    model_exchange: bool,
    /// The Real value references of the event indicators, in declaration order.
    event_indicators: Vec<u32>,
    directional_derivatives: bool,
    /// (state vr, derivative vr) of each continuous state, in state-vector order (the order
    /// in which the derivatives are declared).
    states: Vec<(u32, u32)>,
    by_vr: [Vec<usize>; 4],
    output_reals: Vec<u32>,
    checks: Checks,
}

impl ModelDescription {
    /// Start a description. `identifier` is the `modelIdentifier` (a C identifier; the
    /// shared library is `binaries/linux64/<identifier>.so`) and the default `modelName`.
    pub fn builder(identifier: &str, description: &str) -> ModelDescriptionBuilder {
        ModelDescriptionBuilder {
            identifier: identifier.to_owned(),
            model_name: None,
            description: description.to_owned(),
            author: None,
            version: None,
            copyright: None,
            license: None,
            variables: Vec::new(),
            log_categories: Vec::new(),
            default_experiment: None,
            extra_units: Vec::new(),
            doc_sections: Vec::new(),
            arrays: Vec::new(),
            model_exchange: false,
            directional_derivatives: false,
        }
    }
    /// `modelName`.
    pub fn model_name(&self) -> &str {
        &self.model_name
    }
    /// The model's description.
    pub fn description(&self) -> &str {
        &self.description
    }
    /// `author`, `version`, `copyright`, `license`.
    pub fn meta(&self) -> [(&'static str, Option<&str>); 4] {
        [
            ("author", self.author.as_deref()),
            ("version", self.version.as_deref()),
            ("copyright", self.copyright.as_deref()),
            ("license", self.license.as_deref()),
        ]
    }
    /// The vectors declared with [`ModelDescriptionBuilder::real_vector`], in declaration
    /// order.
    pub fn arrays(&self) -> &[Array] {
        &self.arrays
    }
    /// The array whose first element is Real `vr`, if any.
    pub fn array_starting_at(&self, vr: u32) -> Option<&Array> {
        self.arrays.iter().find(|a| a.first_vr == vr)
    }
    /// The array that contains Real `vr`, if any.
    pub fn array_containing(&self, vr: u32) -> Option<&Array> {
        self.arrays
            .iter()
            .find(|a| (a.first_vr..a.first_vr + a.len).contains(&vr))
    }
    /// The position of variable (`t`, `vr`) in [`Self::variables`].
    pub fn position(&self, t: VarType, vr: u32) -> Option<usize> {
        self.by_vr[t.index()].get(vr as usize).copied()
    }
    /// The model identifier.
    pub fn identifier(&self) -> &str {
        &self.identifier
    }
    /// All variables, in ModelVariables order (ScalarVariable index = position + 1).
    pub fn variables(&self) -> &[Variable] {
        &self.variables
    }
    /// All log categories (standard ones first).
    pub fn log_categories(&self) -> &[(String, String)] {
        &self.log_categories
    }
    /// Whether the model is exported as Model Exchange too.
    pub fn model_exchange(&self) -> bool {
        self.model_exchange
    }
    /// The Real value references of the event indicators (Model Exchange), in order.
    pub fn event_indicators(&self) -> &[u32] {
        &self.event_indicators
    }
    /// Whether the model provides directional derivatives.
    pub fn provides_directional_derivatives(&self) -> bool {
        self.directional_derivatives
    }
    /// The continuous states as (state vr, derivative vr), in state-vector order (empty
    /// unless Model Exchange).
    pub fn continuous_states(&self) -> &[(u32, u32)] {
        &self.states
    }
    /// The default experiment.
    pub fn default_experiment(&self) -> Option<DefaultExperiment> {
        self.default_experiment
    }
    /// The variable of type `t` with value reference `vr`.
    pub fn variable(&self, t: VarType, vr: u32) -> Option<&Variable> {
        self.by_vr[t.index()]
            .get(vr as usize)
            .map(|&i| &self.variables[i])
    }
    /// Value references of the Real outputs.
    pub fn real_outputs(&self) -> &[u32] {
        &self.output_reals
    }
    /// The precomputed per-vr check tables of the set/get fast paths.
    pub(crate) fn checks(&self) -> &Checks {
        &self.checks
    }
    /// Number of variables of type `t`.
    pub fn count(&self, t: VarType) -> usize {
        self.by_vr[t.index()].len()
    }
    /// A [`Values`] holding every variable's start value (0 / false / "" for outputs).
    pub fn start_values(&self) -> Values {
        let mut v = Values {
            reals: vec![0.0; self.count(VarType::Real)],
            integers: vec![0; self.count(VarType::Integer)],
            booleans: vec![false; self.count(VarType::Boolean)],
            strings: vec![String::new(); self.count(VarType::String)],
        };
        for var in &self.variables {
            let i = var.vr as usize;
            match &var.kind {
                Kind::Real { start, .. } => v.reals[i] = start.unwrap_or(0.0),
                Kind::Integer { start, .. } => v.integers[i] = start.unwrap_or(0),
                Kind::Boolean { start } => v.booleans[i] = start.unwrap_or(false),
                Kind::String { start } => v.strings[i] = start.clone().unwrap_or_default(),
            }
        }
        v
    }

    /// The base-unit definition of a unit used by a variable.
    pub fn unit_base(&self, name: &str) -> BaseUnit {
        self.extra_units
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| *b)
            .or_else(|| units::lookup(name))
            .expect("unit checked in build()")
    }
}
