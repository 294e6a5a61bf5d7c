//! Load time of generated chain trusses (and of given files) against their size.
//!
//! `cargo run --release --example urdf_load_scaling -- [line|ladder] BAYS...` generates
//! each chain in memory (see `chain.rs`), loads it with `thermal_creak::urdf::Loader`
//! (including the stiffness check) and prints the file size, the item counts and the
//! wall time of the load. `--write DIR` also writes the files (`DIR/line_BAYS.urdf`) for
//! timing the CLI; `--file PATH` times loading a file instead (e.g. the output of
//! `creak generate box-truss`); `--no-urdf-check` skips urdf-rs's check of the standard
//! elements the truss does not use.

mod chain;

use std::time::Instant;

use chain::{chain_urdf, Chain};
use thermal_creak::urdf::Loader;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut chain = Chain::Line;
    let mut bays = Vec::new();
    let mut files = Vec::new();
    let mut write = None;
    let mut loader = Loader::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "line" => chain = Chain::Line,
            "ladder" => chain = Chain::Ladder,
            "--write" => write = Some(args.next().ok_or("--write needs a directory")?),
            "--file" => files.push(args.next().ok_or("--file needs a path")?),
            "--no-urdf-check" => loader = loader.check_urdf(false),
            n => bays.push(n.parse::<usize>().map_err(|e| format!("`{n}`: {e}"))?),
        }
    }
    if bays.is_empty() && files.is_empty() {
        bays = vec![10_000, 20_000, 40_000];
    }
    println!("| input | file MB | nodes | members | load s |");
    println!("|---|---|---|---|---|");
    for n in bays {
        let text = chain_urdf(chain, n);
        if let Some(dir) = &write {
            std::fs::write(format!("{dir}/{chain:?}_{n}.urdf").to_lowercase(), &text)?;
        }
        let t0 = Instant::now();
        let s = loader.load_str(&text, "chain.urdf")?;
        let dt = t0.elapsed().as_secs_f64();
        let mb = text.len() as f64 / 1e6;
        let (nodes, members) = (s.nodes().len(), s.members().len());
        println!("| {chain:?} chain, {n} bays | {mb:.1} | {nodes} | {members} | {dt:.3} |");
    }
    for f in files {
        let mb = std::fs::metadata(&f)?.len() as f64 / 1e6;
        let t0 = Instant::now();
        let s = loader.load_file(&f)?;
        let dt = t0.elapsed().as_secs_f64();
        let (nodes, members) = (s.nodes().len(), s.members().len());
        println!("| {f} | {mb:.1} | {nodes} | {members} | {dt:.3} |");
    }
    Ok(())
}
