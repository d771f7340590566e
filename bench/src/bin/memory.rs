//! Memory per instance, and a closed loop for counting allocations under valgrind.
//!
//! ```text
//! cargo run --release -p uuv-bench --bin memory              # bytes per instance, RSS of 1,000
//! cargo run --release -p uuv-bench --bin memory -- 1000      # 1000 instances of each (default)
//! valgrind target/release/memory steps 1000                   # "total heap usage: A allocs"
//! valgrind target/release/memory steps 11000                  # same A: no allocation per step
//! ```
//!
//! Bytes come from glibc's `mallinfo2()` (the `.so` files allocate through libc malloc, which a
//! Rust `#[global_allocator]` in this host would not see); RSS from `/proc/self/status`.

use std::hint::black_box;

use uuv_bench::host::heap_in_use;
use uuv_bench::{
    FmuClosedLoop, Fmus, Instance, Mode, controller_instance, plant_instance, rss_and_hwm,
};

fn mib(b: u64) -> f64 {
    b as f64 / (1024.0 * 1024.0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let fmus = Fmus::load().unwrap_or_else(|e| panic!("{e}"));
    if args.get(1).map(String::as_str) == Some("steps") {
        let n: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
        let mut lp = FmuClosedLoop::new(&fmus, Mode::Ftdsmc, n as f64 * uuv_bench::H).unwrap();
        black_box(lp.run(n).unwrap());
        println!("ran {n} closed-loop steps through the C ABI");
        return;
    }
    let count: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);

    // Warm up: the first instantiation builds each FMU's model description (a LazyLock,
    // shared by all instances) and loads libm etc.; measure instances after that.
    {
        let _p = plant_instance(&fmus.plant, "warm", None, None).unwrap();
        let _c = controller_instance(&fmus.controller, "warm", None, Mode::Ftdsmc).unwrap();
    }

    println!("bytes of libc heap per instance (mallinfo2 uordblks + hblkhd, after warm-up):");
    for (label, fmu) in [
        ("uuv_plant", &fmus.plant),
        ("uuv_controller", &fmus.controller),
    ] {
        let h0 = heap_in_use();
        let mut inst = fmu.instantiate("one").unwrap();
        let h1 = heap_in_use();
        inst.setup_experiment(0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let h2 = heap_in_use();
        inst.do_step(0.0, 1e-3).unwrap();
        let mut out = [0.0; 5];
        inst.get_real(&[0, 1, 2, 3, 4], &mut out).unwrap();
        let h3 = heap_in_use();
        drop(inst);
        let h4 = heap_in_use();
        println!(
            "  {label:15} fmi2Instantiate: {:6} B; + initialization: {:6} B; + first step and get: {:4} B; left after fmi2FreeInstance: {} B",
            h1 as i64 - h0 as i64,
            h2 as i64 - h1 as i64,
            h3 as i64 - h2 as i64,
            h4 as i64 - h0 as i64,
        );
    }

    println!("\nRSS of this process holding {count} initialized instances of each FMU:");
    let mut plants: Vec<Instance> = Vec::with_capacity(count);
    let mut controllers: Vec<Instance> = Vec::with_capacity(count);
    let (rss0, _) = rss_and_hwm();
    let h0 = heap_in_use();
    for i in 0..count {
        let mut p = plant_instance(&fmus.plant, &format!("plant{i}"), None, None).unwrap();
        p.do_step(0.0, 1e-3).unwrap();
        plants.push(p);
    }
    let (rss1, _) = rss_and_hwm();
    let h1 = heap_in_use();
    for i in 0..count {
        let mut c =
            controller_instance(&fmus.controller, &format!("ctrl{i}"), None, Mode::Ftdsmc).unwrap();
        c.do_step(0.0, 1e-3).unwrap();
        controllers.push(c);
    }
    let (rss2, hwm2) = rss_and_hwm();
    let h2 = heap_in_use();
    println!(
        "  before: VmRSS {:.1} MiB (the host with both .so loaded)",
        mib(rss0)
    );
    println!(
        "  + {count} plants:      VmRSS +{:.2} MiB ({:.0} B/instance RSS, {:.0} B/instance heap)",
        mib(rss1 - rss0),
        (rss1 - rss0) as f64 / count as f64,
        (h1 - h0) as f64 / count as f64
    );
    println!(
        "  + {count} controllers: VmRSS +{:.2} MiB ({:.0} B/instance RSS, {:.0} B/instance heap)",
        mib(rss2 - rss1),
        (rss2 - rss1) as f64 / count as f64,
        (h2 - h1) as f64 / count as f64
    );
    println!(
        "  total: VmRSS {:.1} MiB, VmHWM {:.1} MiB",
        mib(rss2),
        mib(hwm2)
    );
    drop(controllers);
    drop(plants);
    let h3 = heap_in_use();
    println!(
        "  heap after freeing all: {} B more than before",
        h3 as i64 - h0 as i64
    );
}
