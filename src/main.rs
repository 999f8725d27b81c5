use clap::Parser;

fn main() {
    let cli = scree::cli::Cli::parse();
    std::process::exit(scree::cli::main_with(cli));
}
