//! Writes every target's seeds to `DIR/TARGET/NNNN` for libFuzzer (`make fuzz`).

fn main() {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: seeds DIR");
        std::process::exit(2)
    };
    for (name, _) in spherebody_fuzz::TARGETS {
        let folder = std::path::Path::new(&dir).join(name);
        if let Err(e) = std::fs::create_dir_all(&folder) {
            eprintln!("{}: cannot create: {e}", folder.display());
            std::process::exit(1)
        }
        for (k, seed) in spherebody_fuzz::seeds::seeds(name).iter().enumerate() {
            if let Err(e) = std::fs::write(folder.join(format!("{k:04}")), seed) {
                eprintln!("{}: cannot write: {e}", folder.display());
                std::process::exit(1)
            }
        }
    }
}
