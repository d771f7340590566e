//! The states of an FMU instance (the FMI 2.0 co-simulation state machine, section 4.2.4;
//! FMI 3.0 uses a subset: see each front end's state table).

use serde::{Deserialize, Serialize};

/// The states of the FMI 2.0 co-simulation state machine (section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    /// Never entered: this layer never returns `fmi2Pending`.
    StepCanceled,
    Terminated,
    Error,
    Fatal,
}

impl MachineState {
    pub const COUNT: usize = 8;
    /// Every state, in discriminant order (`ALL[s as usize] == s`).
    pub const ALL: [MachineState; Self::COUNT] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::StepFailed,
        MachineState::StepCanceled,
        MachineState::Terminated,
        MachineState::Error,
        MachineState::Fatal,
    ];

    pub const fn bit(self) -> u16 {
        1 << self as u16
    }
}
