//! One allocation of a commanded generalized force (`uuv::thrusters::Allocator::allocate`):
//! direct against prioritized allocation, per layout, for commands within the limits (both
//! take the pseudo-inverse) and for saturating ones (direct: the LP by vertex enumeration;
//! prioritized: the lexicographic simplex). BENCHMARKS.md, section 14.
//!
//! The commands are 1,024 fixed pseudo-random ones per class, cycled: forces within +-20 N and
//! moments within +-3 N m (every one within the limits), and within +-200 N and +-30 N m (all
//! but a few saturating).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use uuv::Vector5;
use uuv::thrusters::{AllocationMethod, Allocator, ThrusterConfig, ThrusterLayout};

const N: usize = 1024;

fn commands(seed: u64, f: f64, m: f64) -> Vec<Vector5> {
    let mut x = seed;
    let mut uniform = |lo: f64, hi: f64| {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
    };
    (0..N)
        .map(|_| {
            Vector5::new(
                uniform(-f, f),
                uniform(-f, f),
                uniform(-f, f),
                uniform(-m, m),
                uniform(-m, m),
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let within = commands(0x5eed, 20.0, 3.0);
    let saturated = commands(0xbeef, 200.0, 30.0);
    let mut g = c.benchmark_group("allocation");
    for (layout, lname) in [
        (ThrusterLayout::BlueRov2Heavy, "heavy"),
        (ThrusterLayout::FiveThrusters, "five"),
    ] {
        for (method, mname) in [
            (AllocationMethod::Direct, "direct"),
            (AllocationMethod::Prioritized, "prioritized"),
        ] {
            let config = ThrusterConfig {
                allocation: method,
                ..ThrusterConfig::with_layout(layout)
            };
            let alloc = Allocator::new(&config, &config.failed).unwrap();
            for (cmds, cname) in [(&within, "within"), (&saturated, "saturated")] {
                let mut i = 0;
                g.bench_function(format!("{lname}/{mname}/{cname}"), |b| {
                    b.iter(|| {
                        i = (i + 1) % N;
                        black_box(alloc.allocate(black_box(&cmds[i])).unwrap())
                    })
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
