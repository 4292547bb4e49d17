fn main() {
    let p = std::path::PathBuf::from(std::env::args().nth(1).unwrap());
    let s = diffdrive::scene::load_scene(&p).unwrap();
    for kind in [
        diffdrive::scene::PlantKind::Lpv,
        diffdrive::scene::PlantKind::Nonlinear,
    ] {
        let t0 = std::time::Instant::now();
        let r = diffdrive::study::run_case(&s, 0, kind, |_| {});
        println!(
            "{:?} {} {:?} {:?} {:.3}s",
            kind,
            r.outcome,
            r.metrics,
            r.notes,
            t0.elapsed().as_secs_f64()
        );
    }
}
