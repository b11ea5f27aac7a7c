use clap::Parser;

fn main() {
    let cli = slewsway::cli::Cli::parse();
    std::process::exit(slewsway::cli::run(cli));
}
