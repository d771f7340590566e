//! Prints the table of docs/MODEL.md, "What the thrusters can hold": per layout and single
//! failure, the attainable pitch and yaw moments and surge force with the heave force at
//! -(W - B), and whether the paper scenario's demand is attainable.
//!
//! ```text
//! cargo run --release -p uuv --example attainable
//! ```

fn main() {
    print!(
        "{}",
        uuv::thrusters::attainable::capability_table().unwrap()
    );
}
