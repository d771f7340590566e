//! What a Model Exchange FMU of the plant needs beyond the right-hand side
//! [`Plant::derivative`]: exact directional derivatives (Jacobian-vector products) of the
//! state derivative and of the outputs, the event indicators of the validity bounds, and the
//! state nominals (docs/MODEL.md, "Model Exchange: derivatives, Jacobian, events").
//!
//! The continuous state is x = (eta, nu), ten reals in that order; the input is tau. The
//! directional derivatives are forward mode by hand: each primal function of eqs. 1-2 has
//! its tangent next to it (`vehicle/tangent.rs`), and the functions here chain them. The
//! primal values are computed by the Co-Simulation code itself, so they are its bits.

use super::{Plant, PlantOutputs, PlantState};
use crate::Vector5;
use crate::error::{ModelError, check_finite};
use crate::vehicle::{Attitude, PITCH_MAX};

#[cfg(test)]
mod tests;

impl Plant {
    /// The number of event indicators, [`Plant::event_indicators`].
    pub const EVENT_INDICATORS: usize = 6;

    /// (f, df): f = [`Plant::derivative`]`(t, x, tau)` bit for bit, and its directional
    /// derivative df = (df/dx) dx + (df/dtau) dtau (t is not a direction: the disturbance
    /// tau_d(t) depends on t alone, so it drops out of df). With the tangents of
    /// `vehicle/tangent.rs`:
    ///
    /// ```text
    ///     d eta_dot = J(eta) d_nu + J_dot(eta, d_eta) nu
    ///     d nu_dot  = M'^-1 (d_tau - d(C'(nu_r) nu_r) - d(D'(nu_r) nu_r) - d g'(theta)),
    ///     d nu_r    = d_nu - d nu_c(theta, psi)      (nu_r = nu without a current)
    /// ```
    ///
    /// Same errors as [`Plant::derivative`] (a pitch outside the domain).
    pub fn derivative_directional(
        &self,
        t: f64,
        x: &PlantState,
        tau: &Vector5,
        dx: &PlantState,
        dtau: &Vector5,
    ) -> Result<(PlantState, PlantState), ModelError> {
        // The body of `derivative`, with the attitude kept for the tangent.
        let att = Attitude::new(&x.eta)?;
        let f = self.derivative_at(&att, x, &(tau + self.disturbance.at(t)));
        Ok((f, self.derivative_tangent_at(&att, x, dx, dtau)))
    }

    /// The tangent of `derivative_at` at the attitude `att` of `x.eta`.
    fn derivative_tangent_at(
        &self,
        att: &Attitude,
        x: &PlantState,
        dx: &PlantState,
        dtau: &Vector5,
    ) -> PlantState {
        let d_theta = dx.eta[3];
        let d_nu_dot = match &self.current {
            None => self
                .vehicle
                .nu_dot_tangent(att, &x.nu, d_theta, &dx.nu, dtau),
            Some(v) => {
                let nu_r = x.nu - att.current_in_body(v);
                let d_nu_r = dx.nu - att.current_in_body_tangent(v, &dx.eta);
                self.vehicle
                    .nu_dot_tangent(att, &nu_r, d_theta, &d_nu_r, dtau)
            }
        };
        PlantState {
            eta: att.j_mul_tangent(&x.nu, &dx.eta, &dx.nu),
            nu: d_nu_dot,
        }
    }

    /// ((y, nu_dot), (dy, d nu_dot)): (y, nu_dot) = [`Plant::outputs`]`(t, x, tau)` bit for
    /// bit, and the directional derivative of every output: d eta = dx.eta, d nu = dx.nu,
    /// d eta_dot and d nu_dot as in [`Plant::derivative_directional`], d tau_d = 0 and, from
    /// eta_ddot = J nu_dot + J_dot(eta_dot) nu,
    ///
    /// ```text
    ///     d eta_ddot = J d nu_dot + J_dot(d_eta) nu_dot
    ///                + J_dot(d eta_dot) nu + J_dot(eta_dot) d_nu + (dJ_dot/d eta . d_eta) nu.
    /// ```
    ///
    /// Same errors as [`Plant::outputs`], and `NonFinite` when eta_ddot or d eta_ddot is not
    /// finite.
    #[allow(clippy::type_complexity)]
    pub fn outputs_directional(
        &self,
        t: f64,
        x: &PlantState,
        tau: &Vector5,
        dx: &PlantState,
        dtau: &Vector5,
    ) -> Result<((PlantOutputs, Vector5), (PlantOutputs, Vector5)), ModelError> {
        let start = self.start(t, x)?;
        let (y, nu_dot) = self.outputs_at(&start, x, tau);
        y.check_finite()?;
        let att = &start.attitude;
        let d = self.derivative_tangent_at(att, x, dx, dtau);
        let d_eta_ddot = att.j_mul_tangent(&nu_dot, &dx.eta, &d.nu)
            + att.j_dot_mul_tangent(&y.eta_dot, &x.nu, &dx.eta, &d.eta, &dx.nu);
        check_finite(&d_eta_ddot, "the directional derivative of eta_ddot")?;
        let dy = PlantOutputs {
            eta: dx.eta,
            nu: dx.nu,
            eta_dot: d.eta,
            eta_ddot: d_eta_ddot,
            tau_d: Vector5::zeros(),
        };
        Ok(((y, nu_dot), (dy, d.nu)))
    }

    /// The event indicators of the validity bounds at x, positive while x is valid:
    ///
    /// - z_0 = PITCH_MAX - |theta| (the pitch domain of `crate::vehicle::PITCH_MAX`),
    /// - z_{1+i} = nu_max_i - |nu_i| for i = 0..5 (the speed bound `nu_max`).
    ///
    /// z_0 >= 0 exactly when `check_attitude` accepts eta and every z_{1+i} >= 0 exactly when
    /// [`Plant::check_speed`] accepts nu: the Co-Simulation step (`Stepper::step`) is refused
    /// exactly when a z is negative at its end. The sign is exact, not rounded away: a float
    /// difference a - b is zero only for a = b and otherwise has the sign of the exact
    /// difference. A bound is valid when reached (z = 0), refused an ulp beyond it; a NaN
    /// component gives a NaN indicator (and is refused by both checks).
    pub fn event_indicators(&self, x: &PlantState) -> [f64; Plant::EVENT_INDICATORS] {
        let mut z = [0.0; Plant::EVENT_INDICATORS];
        z[0] = PITCH_MAX - x.eta[3].abs();
        for i in 0..5 {
            z[1 + i] = self.nu_max[i] - x.nu[i].abs();
        }
        z
    }

    /// Nominal magnitudes of the state for a solver's error control: 1 m for x, y, z and
    /// 1 rad for theta and psi; 1 m/s for u, v, w and 1 rad/s for q and r. The vehicle is about
    /// 0.5 m long and cruises below 1.5 m/s (its damping data), the paper's trajectory moves
    /// by metres, and angles are order one in radians; all ten are order one, so a relative
    /// tolerance means the same on every component.
    pub fn state_nominals() -> PlantState {
        PlantState {
            eta: Vector5::repeat(1.0),
            nu: Vector5::repeat(1.0),
        }
    }
}
