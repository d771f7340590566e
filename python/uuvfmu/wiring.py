"""The closed loops' connections, by variable name: one definition for the SSP (uuvfmu.ssp), the
container FMU (uuvfmu.container) and, through the SSP, OSP libcosim (uuvfmu.cosim).

Two loops (docs/ARCHITECTURE.md, "The closed-loop protocol"; docs/DEMO.md, "With thrusters, a
current and measurement noise"):

  plant + controller               plant eta, eta_dot, eta_ddot -> controller eta, eta_dot, eta_ddot
                                   controller tau               -> plant tau
  plant + controller + thrusters   plant eta, eta_dot, eta_ddot -> controller eta, eta_dot, eta_ddot
                                   controller tau               -> thrusters tau_cmd
                                  [thrusters tau_alloc          -> controller tau_applied]
                                   thrusters tau                -> plant tau

The bracketed link is the `tau_applied` wiring (docs/DEMO.md, "Failures"): the thrusters' tau_alloc, a
direct feedthrough of their tau_cmd (the force their allocation yields for the command just
set), goes back to the controller's tau_applied, on which FTDSMC's anti-windup then acts. The
controller uses it only with the parameters `TAU_APPLIED_PARAMETERS` (tau_applied_wired =
true), which every host sets with the link (`controller_parameters`). The controller's tau does
not depend on tau_applied, so the link closes no algebraic loop.

The components are named by their instance names (`PLANT`, `CONTROLLER`, `THRUSTERS`), the
variables by the base names of the model descriptions; `scalar_connections` expands each vector
into the FMI 2.0 element names (eta -> eta[1]..eta[5]), checked against each FMU's model
description, so a name an FMU does not have is an error naming it.

Order: the measurement links (plant -> controller) first, then the actuation chain in signal
order (controller -> [thrusters ->] plant), the tau_applied link right after the thrusters'
command. fmpy's container FMU propagates its connections in list order after stepping every
component; this order gives it the data flow of the Gauss-Seidel protocol (uuvfmu.container):
tau_alloc is read after tau_cmd is set, as the fmpy and Rust masters read it. Hosts that
exchange all values at once (libcosim, fmpy.ssp) do not depend on it.

The controller's inputs are fixed (`MEASUREMENTS`); which plant outputs feed them is the
`plant_outputs` argument (default: the same names), so wiring the plant's measured outputs
instead (e.g. ("eta_meas", "eta_dot_meas", "eta_ddot_meas")) is one argument.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from . import PathArg, names

# Instance names of the components (SSP components, container components, libcosim slaves,
# the fmpy master's instances).
PLANT = "plant"
CONTROLLER = "controller"
THRUSTERS = "thrusters"

# The controller's measurement inputs, in the order of `links`.
MEASUREMENTS = ("eta", "eta_dot", "eta_ddot")
# The controller's parameter values the tau_applied link needs (thrusters tau_alloc ->
# controller tau_applied): without tau_applied_wired the controller ignores its tau_applied input.
TAU_APPLIED_PARAMETERS: dict[str, names.Scalar] = {"tau_applied_wired": True}

# The plant's measured outputs (its measurement noise and bias, docs/MODEL.md "Measurement
# noise"), in the same order: `plant_outputs=MEASURED` gives the controller what a navigation
# system reports.
MEASURED = ("eta_meas", "eta_dot_meas", "eta_ddot_meas")


@dataclass(frozen=True)
class Link:
    """One vector connection: output `start_var` of component `start` -> input `end_var` of
    component `end` (base names, as in the FMI 3.0 model descriptions; the FMI 2.0 element
    names come from `scalar_connections`)."""

    start: str
    start_var: str
    end: str
    end_var: str


def components(thrusters: bool = False) -> tuple[str, ...]:
    """The instance names of the loop's components: plant and controller, and the thrusters
    when `thrusters` is true."""
    return (PLANT, CONTROLLER, THRUSTERS) if thrusters else (PLANT, CONTROLLER)


def component_fmus(plant_fmu: PathArg, controller_fmu: PathArg,
                   thrusters_fmu: PathArg | None = None) -> dict[str, PathArg]:
    """{instance name: .fmu} of the loop's components, in the order of `components`: the
    thrusters included when `thrusters_fmu` is given."""
    fmus: dict[str, PathArg] = {PLANT: plant_fmu, CONTROLLER: controller_fmu}
    if thrusters_fmu is not None:
        fmus[THRUSTERS] = thrusters_fmu
    return fmus


def links(thrusters: bool = False, plant_outputs: Sequence[str] = MEASUREMENTS,
          tau_applied: bool = False) -> list[Link]:
    """The loop's vector connections, measurement links first, then the actuation chain.

    Parameters
    ----------
    thrusters : bool
        False: controller tau -> plant tau. True: controller tau -> thrusters tau_cmd,
        thrusters tau -> plant tau.
    plant_outputs : sequence of str
        The plant outputs wired to the controller's inputs `MEASUREMENTS` (eta, eta_dot,
        eta_ddot), element by element; default the outputs of the same names.
    tau_applied : bool
        With `thrusters` only: also thrusters tau_alloc -> controller tau_applied, right after
        controller tau -> thrusters tau_cmd. The controller then needs the parameters of
        `controller_parameters(tau_applied=True)`.

    Returns
    -------
    list of Link

    Raises
    ------
    ValueError
        For `tau_applied` without `thrusters`, or `plant_outputs` of another length than
        `MEASUREMENTS`.
    """
    if len(plant_outputs) != len(MEASUREMENTS):
        raise ValueError(f"plant_outputs: {len(MEASUREMENTS)} names for the controller's inputs "
                         f"{MEASUREMENTS}, got {tuple(plant_outputs)}")
    check_tau_applied(thrusters, tau_applied)
    out = [Link(PLANT, p, CONTROLLER, c) for p, c in zip(plant_outputs, MEASUREMENTS)]
    if thrusters:
        out.append(Link(CONTROLLER, "tau", THRUSTERS, "tau_cmd"))
        if tau_applied:
            out.append(Link(THRUSTERS, "tau_alloc", CONTROLLER, "tau_applied"))
        out.append(Link(THRUSTERS, "tau", PLANT, "tau"))
    else:
        out.append(Link(CONTROLLER, "tau", PLANT, "tau"))
    return out


def check_tau_applied(thrusters: bool, tau_applied: bool, argument: str = "tau_applied",
                      thrusters_argument: str = "thrusters") -> None:
    """ValueError, naming `argument`, for the tau_applied wiring without the thrusters it takes
    tau_alloc from (`thrusters_argument`: how the caller names the thrusters' argument)."""
    if tau_applied and not thrusters:
        raise ValueError(f"{argument}: the tau_applied wiring (thrusters tau_alloc -> controller "
                         f"tau_applied) needs the thruster FMU ({thrusters_argument})")


def controller_parameters(tau_applied: bool = False) -> dict[str, names.Scalar]:
    """The controller parameter values the loop's wiring needs: `TAU_APPLIED_PARAMETERS` with
    the tau_applied link, none without (the controller's defaults)."""
    return dict(TAU_APPLIED_PARAMETERS) if tau_applied else {}


def inputs_of(component: str, loop: Sequence[Link]) -> list[str]:
    """The connected inputs (base names) of `component` in `loop`, in link order."""
    return [lk.end_var for lk in loop if lk.end == component]


def outputs_of(component: str, loop: Sequence[Link]) -> list[str]:
    """The connected outputs (base names) of `component` in `loop`, in link order, each once."""
    return list(dict.fromkeys(lk.start_var for lk in loop if lk.start == component))


def element_names(fmu_path: PathArg, base: str, n: int) -> list[str]:
    """The FMI 2.0 names of the variable `base` of n elements: base[1]..base[n], or the scalar
    `base` for n = 0 (the (base, n) convention of the recorded and exposed outputs); KeyError,
    naming it, for a variable the FMU does not have."""
    return [names.scalar_name(fmu_path, base)] if n == 0 else names.vector_names(fmu_path, base, n)


def scalar_connections(loop: Sequence[Link],
                       fmus: Mapping[str, PathArg]) -> list[tuple[str, str, str, str]]:
    """(start component, start element name, end component, end element name) for every scalar
    connection of `loop` between FMI 2.0 FMUs (`fmus`: instance name -> .fmu), in link order.

    KeyError, naming the FMU and the variable, for a vector an FMU does not have."""
    out = []
    for lk in loop:
        a = names.vector_names(fmus[lk.start], lk.start_var)
        b = names.vector_names(fmus[lk.end], lk.end_var)
        out += [(lk.start, x, lk.end, y) for x, y in zip(a, b)]
    return out
