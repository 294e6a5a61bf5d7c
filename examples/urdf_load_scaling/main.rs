//! Load time of generated chain trusses against their size.
//!
//! `cargo run --release --example urdf_load_scaling -- [line|ladder] BAYS...` generates
//! each chain in memory (see `chain.rs`), loads it with `thermal_creak::urdf::load_str`
//! (including the stiffness check) and prints the file size, the item counts and the
//! wall time of the load. `--write DIR` also writes the files (`DIR/chain_BAYS.urdf`) for
//! timing the CLI.

mod chain;

use std::time::Instant;

use chain::{chain_urdf, Chain};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut chain = Chain::Line;
    let mut bays = Vec::new();
    let mut write = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "line" => chain = Chain::Line,
            "ladder" => chain = Chain::Ladder,
            "--write" => write = Some(args.next().ok_or("--write needs a directory")?),
            n => bays.push(n.parse::<usize>().map_err(|e| format!("`{n}`: {e}"))?),
        }
    }
    if bays.is_empty() {
        bays = vec![10_000, 20_000, 40_000];
    }
    println!("| chain | bays | file MB | nodes | members | load s |");
    println!("|---|---|---|---|---|---|");
    for n in bays {
        let text = chain_urdf(chain, n);
        if let Some(dir) = &write {
            std::fs::write(format!("{dir}/{chain:?}_{n}.urdf").to_lowercase(), &text)?;
        }
        let t0 = Instant::now();
        let s = thermal_creak::urdf::load_str(&text, "chain.urdf")?;
        let dt = t0.elapsed().as_secs_f64();
        println!(
            "| {chain:?} | {n} | {:.1} | {} | {} | {dt:.3} |",
            text.len() as f64 / 1e6,
            s.nodes().len(),
            s.members().len()
        );
    }
    Ok(())
}
