//! Reference specs of the command line and the examples: `line:SPEED[,HEADING[,X0,Y0]]`,
//! `circle:RADIUS,SPEED[,CX,CY]`, `lemniscate:SIZE,SPEED[,CX,CY]`,
//! `polyline:SPEED;X,Y;X,Y[;...]`, `csv:FILE[,SPEED]`.

use wmr_runtime::reference::{Circle, Lemniscate, Line, Polyline, Reference};

/// A reference parsed from a spec (see [`parse_reference`]).
pub type BoxedReference = Box<dyn Reference<f64>>;

/// Parses a reference spec:
/// `line:SPEED[,HEADING[,X0,Y0]]`, `circle:RADIUS,SPEED[,CX,CY]`,
/// `lemniscate:SIZE,SPEED[,CX,CY]`, `polyline:SPEED;X,Y;X,Y[;...]` or
/// `csv:FILE[,SPEED]` (waypoints `x,y` per line; `#` comments and a header allowed).
/// Angles in radians, lengths in metres, speeds in m/s. `duration` bounds a line.
pub fn parse_reference(spec: &str, duration: f64) -> Result<BoxedReference, String> {
    let (kind, rest) = spec
        .split_once(':')
        .ok_or_else(|| format!("reference `{spec}`: expected KIND:PARAMS, e.g. circle:2,0.5"))?;
    let nums = |s: &str, min: usize, max: usize| -> Result<Vec<f64>, String> {
        let v: Vec<f64> = s
            .split(',')
            .map(|p| {
                p.trim()
                    .parse::<f64>()
                    .map_err(|_| format!("reference `{spec}`: `{p}` is not a number"))
            })
            .collect::<Result<_, _>>()?;
        if v.len() < min || v.len() > max || v.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "reference `{spec}`: expected {min} to {max} finite numbers after `{kind}:`"
            ));
        }
        Ok(v)
    };
    let positive = |x: f64, what: &str| {
        if x > 0.0 {
            Ok(x)
        } else {
            Err(format!("reference `{spec}`: {what} must be positive, found {x}"))
        }
    };
    Ok(match kind {
        "line" => {
            let v = nums(rest, 1, 4)?;
            let g = |i: usize| v.get(i).copied().unwrap_or(0.0);
            Box::new(Line {
                x0: g(2),
                y0: g(3),
                heading: g(1),
                speed: positive(v[0], "speed")?,
                duration,
            })
        }
        "circle" => {
            let v = nums(rest, 2, 4)?;
            let g = |i: usize| v.get(i).copied().unwrap_or(0.0);
            Box::new(Circle {
                cx: g(2),
                cy: g(3),
                radius: positive(v[0], "radius")?,
                speed: positive(v[1], "speed")?,
                phase: 0.0,
            })
        }
        "lemniscate" => {
            let v = nums(rest, 2, 4)?;
            let g = |i: usize| v.get(i).copied().unwrap_or(0.0);
            Box::new(Lemniscate {
                cx: g(2),
                cy: g(3),
                size: positive(v[0], "size")?,
                speed: positive(v[1], "speed")?,
            })
        }
        "polyline" => {
            let mut parts = rest.split(';');
            let speed = positive(nums(parts.next().unwrap_or(""), 1, 1)?[0], "speed")?;
            let points: Vec<[f64; 2]> =
                parts.map(|p| nums(p, 2, 2).map(|v| [v[0], v[1]])).collect::<Result<_, _>>()?;
            Box::new(polyline(points, speed, spec)?)
        }
        "csv" => {
            let (file, speed) = match rest.rsplit_once(',') {
                Some((f, s)) if s.trim().parse::<f64>().is_ok() => {
                    (f, s.trim().parse::<f64>().unwrap_or(0.5))
                }
                _ => (rest, 0.5),
            };
            let text = std::fs::read_to_string(file)
                .map_err(|e| format!("reference `{spec}`: cannot read `{file}`: {e}"))?;
            Box::new(polyline(parse_waypoints(&text, file)?, positive(speed, "speed")?, spec)?)
        }
        other => {
            return Err(format!(
                "reference `{spec}`: unknown kind `{other}`: expected line, circle, lemniscate, polyline or csv"
            ));
        }
    })
}

fn polyline(
    points: Vec<[f64; 2]>,
    speed: f64,
    spec: &str,
) -> Result<Polyline<Vec<[f64; 2]>>, String> {
    if points.len() < 2 {
        return Err(format!("reference `{spec}`: a polyline needs at least two waypoints"));
    }
    Ok(Polyline { points, speed })
}

/// Waypoints from CSV text: `x,y` per line; blank lines, `#` comments and one header
/// line of non-numbers are skipped.
pub fn parse_waypoints(text: &str, file: &str) -> Result<Vec<[f64; 2]>, String> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let cols: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Option<Vec<f64>> = cols.iter().take(2).map(|c| c.parse::<f64>().ok()).collect();
        match parsed {
            Some(v) if v.len() == 2 && v.iter().all(|x| x.is_finite()) => out.push([v[0], v[1]]),
            _ if out.is_empty() && i == 0 => {} // a header
            _ => return Err(format!("{file}:{}: expected `x,y` (metres), found `{line}`", i + 1)),
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waypoints_from_csv() {
        let text = "x,y\n0,0\n# a comment\n4, 0\n\n4,3 # corner\n";
        assert_eq!(
            parse_waypoints(text, "w.csv").unwrap(),
            vec![[0.0, 0.0], [4.0, 0.0], [4.0, 3.0]]
        );
        assert_eq!(
            parse_waypoints("0,0\n1,x\n", "w.csv").unwrap_err(),
            "w.csv:2: expected `x,y` (metres), found `1,x`"
        );
        let r = parse_reference("polyline:0.5;0,0;4,0;4,3", 1.0).unwrap();
        assert_eq!(r.duration(), 14.0);
        assert!(parse_reference("circle:1", 1.0).is_err());
    }
}
