//! `creak`: the thermal-creak command line.

fn main() {
    println!("creak");
}
