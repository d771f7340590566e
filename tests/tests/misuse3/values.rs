//! FMI 3.0 misuse cases: array sizes (`nValues`), value references (unknown, inside an
//! array, of another type), `time`.

use super::*;

pub(crate) fn cases() -> Vec<Case> {
    vec![
        // -- nValues against the arrays' dimensions --
        case(
            "fmi3SetFloat64 of a 5-array with nValues = 4 (too few)",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::FIRST], &[0.5; 4]),
            ERROR,
            "fmi3SetFloat64: nValues = 4, but the 1 value references hold 5 values (an array counts all its elements)",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of a 5-array with nValues = 6 (too many)",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::FIRST], &[0.5; 6]),
            ERROR,
            "fmi3SetFloat64: nValues = 6, but the 1 value references hold 5 values",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of a 5-array with nValues = 0",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::FIRST], &[]),
            ERROR,
            "fmi3SetFloat64: nValues = 0, but the 1 value references hold 5 values",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of a 5-array into 4 values",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[vr::FIRST], &mut [0.0; 4]),
            ERROR,
            "fmi3GetFloat64: nValues = 4, but the 1 value references hold 5 values",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of a 5-array into 6 values (nothing past nValues written)",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| {
                let mut out = [7.0; 6];
                let s = i.get_float64(&[vr::FIRST], &mut out);
                assert!(out.iter().all(|&x| x == 7.0), "{out:?}");
                s
            },
            ERROR,
            "fmi3GetFloat64: nValues = 6, but the 1 value references hold 5 values",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of two 5-arrays into 9 values",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[vr::FIRST, vr::FIRST + 5], &mut [0.0; 9]),
            ERROR,
            "fmi3GetFloat64: nValues = 9, but the 2 value references hold 10 values",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of no value references into 3 values",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[], &mut [0.0; 3]),
            ERROR,
            "fmi3GetFloat64: nValues = 3, but the 0 value references hold 0 values",
            Unchanged,
        ),
        case(
            "fmi3GetInt32 of two scalars into 1 value",
            Controller,
            "fmi3GetInt32",
            Stepping,
            |_, i| i.get_int32(&[vr::C_MODE, vr::C_MODE + 1], &mut [0]),
            ERROR,
            "fmi3GetInt32: nValues = 1, but the 2 value references hold 2 values",
            Unchanged,
        ),
        case(
            "fmi3SetBoolean of a scalar with nValues = 2",
            PlantAndController,
            "fmi3SetBoolean",
            Init,
            |_, i| i.set_boolean(&[vr::BOOLEAN], &[true, true]),
            ERROR,
            "fmi3SetBoolean: nValues = 2, but the 1 value references hold 1 values",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of an array and time with 5 values (time is refused first)",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::FIRST, vr::TIME], &[0.5; 5]),
            ERROR,
            "fmi3SetFloat64: `time` (value reference 0) is the independent variable: it cannot be set",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of two arrays in one call (10 values, valid)",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| {
                let mut both = [0.0; 10];
                let s = i.get_float64(&[vr::FIRST + 5, vr::FIRST], &mut both);
                let (a, b) = (i.float64s(vr::FIRST + 5), i.float64s(vr::FIRST));
                assert_eq!((&both[..5], &both[5..]), (&a[..], &b[..]));
                s
            },
            OK,
            "",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of the same array twice (10 values: the second wins)",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| {
                let x = [0.1, 0.2, 0.3, 0.4, 0.5, 1.1, 1.2, 1.3, 1.4, 1.5];
                i.set_float64(&[vr::FIRST, vr::FIRST], &x)
            },
            OK,
            "",
            Custom(|f, i| {
                assert_eq!(i.float64s(vr::FIRST), [1.1, 1.2, 1.3, 1.4, 1.5]);
                continue_life(f, i, Stepping);
            }),
        ),
        case(
            "fmi3GetFloat64 with nvr = 0, nValues = 0 and NULL arrays",
            All,
            "fmi3GetFloat64",
            Stepping,
            // SAFETY: no values: the FMU must not touch the (NULL) arrays.
            |_, i| unsafe {
                i.fmu().binding().fmi3GetFloat64(
                    i.instance(),
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    0,
                )
            },
            OK,
            "",
            Unchanged,
        ),
        // -- value references --
        case(
            "fmi3GetFloat64 of an unknown value reference (999999)",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[999_999], &mut [0.0]),
            ERROR,
            "fmi3GetFloat64: value reference 999999 is not a Float64 variable: no variable has it",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of vr 1 (the block of time holds only time)",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[1], &mut [0.0]),
            ERROR,
            "fmi3GetFloat64: value reference 1 is not a Float64 variable: no variable has it",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of u32::MAX",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[u32::MAX], &mut [0.0]),
            ERROR,
            "fmi3GetFloat64: value reference 4294967295 is not a Float64 variable: no variable has it",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of vr 1003, inside the 5-array at 1000",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[vr::FIRST + 3], &mut [0.0]),
            ERROR,
            "fmi3GetFloat64: value reference 1003 is not a Float64 variable: no variable has it (an array has the value reference of its first element only)",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of vr 1004, the last element of the array at 1000",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::FIRST + 4], &[0.5]),
            ERROR,
            "fmi3SetFloat64: value reference 1004 is not a Float64 variable: no variable has it (an array has the value reference of its first element only)",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of a valid and an unknown vr (nothing is written)",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::FIRST, 999_999], &[0.5; 6]),
            ERROR,
            "fmi3SetFloat64: value reference 999999 is not a Float64 variable",
            Unchanged,
        ),
        past_the_last(Plant, VarType::Real),
        past_the_last(Controller, VarType::Integer),
        past_the_last(Plant, VarType::Integer),
        case(
            "fmi3GetString of vr 4000 (no String variables)",
            All,
            "fmi3GetString",
            Stepping,
            |_, i| raw::call(i, i.instance(), "fmi3GetString"),
            ERROR,
            "fmi3GetString: value reference 4000 is not a String variable: no variable has it",
            Unchanged,
        ),
        case(
            "fmi3SetString of vr 4000 (no String variables)",
            All,
            "fmi3SetString",
            Init,
            |_, i| raw::call(i, i.instance(), "fmi3SetString"),
            ERROR,
            "fmi3SetString: value reference 4000 is not a String variable: no variable has it",
            Unchanged,
        ),
        // -- a value reference of another type --
        case(
            "fmi3GetInt32 of a Float64 array (vr 1000)",
            All,
            "fmi3GetInt32",
            Stepping,
            |_, i| i.get_int32(&[vr::FIRST], &mut [0; 5]),
            ERROR,
            "fmi3GetInt32: value reference 1000 is not an Int32 variable: it is the Float64 variable `",
            Unchanged,
        ),
        case(
            "fmi3SetBoolean of an Int32 variable (mode, vr 2000)",
            Controller,
            "fmi3SetBoolean",
            Init,
            |_, i| i.set_boolean(&[vr::C_MODE], &[true]),
            ERROR,
            "fmi3SetBoolean: value reference 2000 is not a Boolean variable: it is the Int32 variable `mode`",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of a Boolean variable (vr 3000)",
            Plant,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[vr::P_DISTURBANCE], &mut [0.0]),
            ERROR,
            "fmi3GetFloat64: value reference 3000 is not a Float64 variable: it is the Boolean variable `disturbance_enabled`",
            Unchanged,
        ),
        case(
            "fmi3SetInt32 of a Boolean variable (saturation_enabled, vr 3000)",
            Controller,
            "fmi3SetInt32",
            Init,
            |_, i| i.set_int32(&[vr::C_SATURATION], &[1]),
            ERROR,
            "fmi3SetInt32: value reference 3000 is not an Int32 variable: it is the Boolean variable `saturation_enabled`",
            Unchanged,
        ),
        case(
            "fmi3GetBoolean of time (vr 0)",
            All,
            "fmi3GetBoolean",
            Stepping,
            |_, i| i.get_boolean(&[vr::TIME], &mut [false]),
            ERROR,
            "fmi3GetBoolean: value reference 0 is not a Boolean variable: it is the independent variable `time`, a Float64",
            Unchanged,
        ),
        case(
            "fmi3GetInt32 of an Int32 and a Float64 vr (nothing is read)",
            Controller,
            "fmi3GetInt32",
            Stepping,
            |_, i| {
                let mut out = [-7; 6];
                let s = i.get_int32(&[vr::C_MODE, vr::C_TAU], &mut out);
                assert_eq!(out, [-7; 6]);
                s
            },
            ERROR,
            "fmi3GetInt32: value reference 1030 is not an Int32 variable: it is the Float64 variable `tau`",
            Unchanged,
        ),
        // -- time --
        case(
            "fmi3GetFloat64 of time in step mode (2 ms)",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| {
                let mut t = [0.0];
                let s = i.get_float64(&[vr::TIME], &mut t);
                assert_eq!(t[0].to_bits(), (H + H).to_bits());
                s
            },
            OK,
            "",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of time in initialization mode (the start time)",
            All,
            "fmi3GetFloat64",
            Init,
            |_, i| {
                let mut t = [f64::NAN];
                let s = i.get_float64(&[vr::TIME], &mut t);
                assert_eq!(t, [0.0]);
                s
            },
            OK,
            "",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of time at 2e6 s + 1 ms",
            All,
            "fmi3GetFloat64",
            Far,
            |_, i| {
                let mut t = [0.0];
                let s = i.get_float64(&[vr::TIME], &mut t);
                assert_eq!(t[0].to_bits(), (FAR_T + 1e-3).to_bits());
                s
            },
            OK,
            "",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of time, an array and time again (7 values)",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| {
                let mut out = [0.0; 7];
                let s = i.get_float64(&[vr::TIME, vr::FIRST, vr::TIME], &mut out);
                assert_eq!((out[0], out[6]), (2.0 * H, 2.0 * H));
                assert_eq!(&out[1..6], &i.float64s(vr::FIRST)[..]);
                s
            },
            OK,
            "",
            Unchanged,
        ),
        case(
            "fmi3GetFloat64 of time into 2 values",
            All,
            "fmi3GetFloat64",
            Stepping,
            |_, i| i.get_float64(&[vr::TIME], &mut [0.0; 2]),
            ERROR,
            "fmi3GetFloat64: nValues = 2, but the 1 value references hold 1 values",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of time",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::TIME], &[5.0]),
            ERROR,
            "fmi3SetFloat64: `time` (value reference 0) is the independent variable: it cannot be set (its value is the start time, then each step's end)",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of time in initialization mode",
            All,
            "fmi3SetFloat64",
            Init,
            |_, i| i.set_float64(&[vr::TIME], &[5.0]),
            ERROR,
            "fmi3SetFloat64: `time` (value reference 0) is the independent variable",
            Unchanged,
        ),
        case(
            "fmi3SetFloat64 of an input array and time (nothing is written)",
            All,
            "fmi3SetFloat64",
            Stepping,
            |_, i| i.set_float64(&[vr::FIRST, vr::TIME], &[0.5, 0.5, 0.5, 0.5, 0.5, 9.0]),
            ERROR,
            "fmi3SetFloat64: `time` (value reference 0) is the independent variable",
            Unchanged,
        ),
    ]
}
