//! Zero-level contours: marching squares for continuous maps, cell-edge boundaries for binary ones.

/// A line segment in data coordinates.
pub(crate) type Segment = ((f64, f64), (f64, f64));

/// Segments of the `z = 0` contour by marching squares over the grid of cell centres
/// (`z[iy][ix]` at `(x[ix], y[iy])`). Squares with a non-finite corner are skipped; saddles are
/// resolved with the mean of the four corners.
pub(crate) fn zero_contour(x: &[f64], y: &[f64], z: &[Vec<f64>]) -> Vec<Segment> {
    let mut out = Vec::new();
    for iy in 0..y.len().saturating_sub(1) {
        for ix in 0..x.len().saturating_sub(1) {
            let corner = |dx: usize, dy: usize| -> Option<((f64, f64), f64)> {
                let v = *z.get(iy + dy)?.get(ix + dx)?;
                v.is_finite().then_some(((x[ix + dx], y[iy + dy]), v))
            };
            let (Some(c00), Some(c10), Some(c11), Some(c01)) =
                (corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1))
            else {
                continue;
            };
            square_segments([c00, c10, c11, c01], &mut out);
        }
    }
    out
}

/// Contour segments of one square with corners in the order (0,0), (1,0), (1,1), (0,1).
fn square_segments(c: [((f64, f64), f64); 4], out: &mut Vec<Segment>) {
    let pos = c.map(|(_, v)| v > 0.0);
    if pos.iter().all(|&p| p) || pos.iter().all(|&p| !p) {
        return;
    }
    // Edge k joins corner k and corner k+1: bottom, right, top, left.
    let crossing = |k: usize| -> (f64, f64) {
        let ((pa, za), (pb, zb)) = (c[k], c[(k + 1) % 4]);
        let t = za / (za - zb);
        (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
    };
    let centre_pos = c.iter().map(|(_, v)| v).sum::<f64>() > 0.0;
    // A saddle cuts off each corner whose sign differs from the centre's; any other pattern
    // crosses exactly two edges, joined by one segment.
    let n_pos = pos.iter().filter(|&&p| p).count();
    if n_pos == 2 && pos[0] == pos[2] {
        // Saddle: corners 0 and 2 share a sign, 1 and 3 the other.
        for (k, &corner_pos) in pos.iter().enumerate() {
            if corner_pos != centre_pos {
                out.push((crossing((k + 3) % 4), crossing(k)));
            }
        }
        return;
    }
    let crossed: Vec<usize> = (0..4).filter(|&k| pos[k] != pos[(k + 1) % 4]).collect();
    if let [a, b] = crossed[..] {
        out.push((crossing(a), crossing(b)));
    }
}

/// Cell-edge segments separating cells of different (defined) class, with cell edges `ex`
/// (length nx + 1) and `ey` (length ny + 1) and classes `class[iy][ix]`.
pub(crate) fn class_boundary(ex: &[f64], ey: &[f64], class: &[Vec<Option<bool>>]) -> Vec<Segment> {
    let mut out = Vec::new();
    for (iy, row) in class.iter().enumerate() {
        for (ix, &c) in row.iter().enumerate() {
            let Some(c) = c else { continue };
            if let Some(Some(right)) = row.get(ix + 1) {
                if *right != c {
                    out.push(((ex[ix + 1], ey[iy]), (ex[ix + 1], ey[iy + 1])));
                }
            }
            if let Some(Some(above)) = class.get(iy + 1).and_then(|r| r.get(ix)) {
                if *above != c {
                    out.push(((ex[ix], ey[iy + 1]), (ex[ix + 1], ey[iy + 1])));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_zero_line_is_found_where_expected() {
        let x = [0.0, 1.0, 2.0];
        let y = [0.0, 1.0];
        // z = x - 0.5: zero at x = 0.5 in the first column of squares only.
        let z = vec![vec![-0.5, 0.5, 1.5], vec![-0.5, 0.5, 1.5]];
        let segs = zero_contour(&x, &y, &z);
        assert_eq!(segs.len(), 1);
        let ((x0, _), (x1, _)) = segs[0];
        assert!((x0 - 0.5).abs() < 1e-12 && (x1 - 0.5).abs() < 1e-12);
    }

    #[test]
    fn boundary_between_classes() {
        let ex = [0.0, 1.0, 2.0];
        let ey = [0.0, 1.0];
        let class = vec![vec![Some(true), Some(false)]];
        assert_eq!(
            class_boundary(&ex, &ey, &class),
            vec![((1.0, 0.0), (1.0, 1.0))]
        );
    }
}
