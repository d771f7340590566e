"""The closed loops' connections, by variable name: one definition for the SSP (uuvfmu.ssp), the
container FMU (uuvfmu.container) and, through the SSP, OSP libcosim (uuvfmu.cosim).

Two loops (docs/ARCHITECTURE.md, "The closed-loop protocol"; README, "With thrusters"):

  plant + controller               plant eta, eta_dot, eta_ddot -> controller eta, eta_dot, eta_ddot
                                   controller tau               -> plant tau
  plant + controller + thrusters   plant eta, eta_dot, eta_ddot -> controller eta, eta_dot, eta_ddot
                                   controller tau               -> thrusters tau_cmd
                                   thrusters tau                -> plant tau

The components are named by their instance names (`PLANT`, `CONTROLLER`, `THRUSTERS`), the
variables by the base names of the model descriptions; `scalar_connections` expands each vector
into the FMI 2.0 element names (eta -> eta[1]..eta[5]), checked against each FMU's model
description, so a name an FMU does not have is an error naming it.

Order: the measurement links (plant -> controller) first, then the actuation chain in signal
order (controller -> [thrusters ->] plant). fmpy's container FMU propagates its connections in
list order after stepping every component; this order gives it the data flow of the
Gauss-Seidel protocol (uuvfmu.container). Hosts that exchange all values at once (libcosim,
fmpy.ssp) do not depend on it.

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


def links(thrusters: bool = False, plant_outputs: Sequence[str] = MEASUREMENTS) -> list[Link]:
    """The loop's vector connections, measurement links first, then the actuation chain.

    Parameters
    ----------
    thrusters : bool
        False: controller tau -> plant tau. True: controller tau -> thrusters tau_cmd,
        thrusters tau -> plant tau.
    plant_outputs : sequence of str
        The plant outputs wired to the controller's inputs `MEASUREMENTS` (eta, eta_dot,
        eta_ddot), element by element; default the outputs of the same names.

    Returns
    -------
    list of Link
    """
    if len(plant_outputs) != len(MEASUREMENTS):
        raise ValueError(f"plant_outputs: {len(MEASUREMENTS)} names for the controller's inputs "
                         f"{MEASUREMENTS}, got {tuple(plant_outputs)}")
    out = [Link(PLANT, p, CONTROLLER, c) for p, c in zip(plant_outputs, MEASUREMENTS)]
    if thrusters:
        out += [Link(CONTROLLER, "tau", THRUSTERS, "tau_cmd"), Link(THRUSTERS, "tau", PLANT, "tau")]
    else:
        out.append(Link(CONTROLLER, "tau", PLANT, "tau"))
    return out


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
