//! The CPU side of the trails: what to upload of a trail this frame
//! ([`plan_upload`], from what the GPU already holds: [`TrailState`]) and
//! which of its segments to draw ([`draw_ranges`], [`screen_stride`]), so
//! that a frame's cost stays bounded however long the history. No GPU here.

use crate::render::scene::TrailPoint;

/// The newest points of a trail always drawn one by one; older ones may be
/// drawn with a stride (see [`draw_ranges`]).
pub(super) const RECENT_POINTS: usize = 1024;
/// Most segments drawn for the older part of a trail.
pub(super) const OLDER_SEGMENT_BUDGET: usize = 1024;
/// The newest points of a trail whose hidden parts (inside the payload,
/// behind the mast) are drawn faintly; the older, faded history is not.
pub(super) const HIDDEN_POINTS: usize = 256;

/// What the renderer remembers of a trail it has uploaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TrailState {
    pub(super) generation: u64,
    /// Points in the texture.
    pub(super) uploaded: usize,
    /// The last of them, to check the prefix is still the one uploaded.
    pub(super) last: Option<TrailPoint>,
    /// Points the texture holds.
    pub(super) capacity: usize,
    /// Sums of the distances between consecutive anchors and between
    /// consecutive offsets (local units): the drawn length is at most
    /// anchor_length + scale · offset_length.
    pub(super) anchor_length: f64,
    pub(super) offset_length: f64,
}

/// The two sums of [`TrailState`] over `points`, from the point before them (if any).
pub(super) fn lengths(before: Option<TrailPoint>, points: &[TrailPoint]) -> (f64, f64) {
    let dist = |a: [f32; 3], b: [f32; 3]| {
        glam::Vec3::from_array(a)
            .as_dvec3()
            .distance(glam::Vec3::from_array(b).as_dvec3())
    };
    let mut prev = before;
    let (mut la, mut lo) = (0.0, 0.0);
    for p in points {
        if let Some(q) = prev {
            la += dist(q.anchor, p.anchor);
            lo += dist(q.offset, p.offset);
        }
        prev = Some(*p);
    }
    (la, lo)
}

/// What to send to the GPU for a trail this frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum TrailUpload {
    /// The texture already holds every point.
    Nothing,
    /// Append the points from this index on.
    Tail { from: usize },
    /// Make a new texture (first sight, reset, shrink, changed prefix, or full) and upload all.
    Rebuild,
}

/// Decides how to bring the GPU copy of `points` up to date.
pub(super) fn plan_upload(
    cached: Option<&TrailState>,
    generation: u64,
    points: &[TrailPoint],
) -> TrailUpload {
    let Some(c) = cached else {
        return TrailUpload::Rebuild;
    };
    let prefix_kept = c.generation == generation
        && points.len() >= c.uploaded
        && (c.uploaded == 0 || Some(points[c.uploaded - 1]) == c.last);
    if !prefix_kept || points.len() > c.capacity {
        TrailUpload::Rebuild
    } else if points.len() == c.uploaded {
        TrailUpload::Nothing
    } else {
        TrailUpload::Tail { from: c.uploaded }
    }
}

/// On-screen length below which a trail's segments are merged, px.
const MIN_SEGMENT_PX: f32 = 2.5;

/// The draws of a trail of `n` points: `(first point, stride, segments)`.
/// Segment k of a draw joins points first + k·stride and
/// min(first + (k + 1)·stride, n − 1), so the newest point is always reached.
///
/// * `min_stride`: points closer on screen than a pixel or two add nothing;
///   the caller passes the stride that makes segments about
///   [`MIN_SEGMENT_PX`] long (1 when they already are).
/// * The newest [`RECENT_POINTS`] segments are drawn at that stride. Older
///   points, when there are many, are drawn every `stride`-th, keeping that
///   part under [`OLDER_SEGMENT_BUDGET`] segments, so the cost of a frame stays
///   bounded however long the history (at most RECENT_POINTS +
///   OLDER_SEGMENT_BUDGET + one older stride's worth); the older part is
///   faded anyway, and drawn 1 px wide.
///
/// Strides are powers of two and draws start at multiples of them, so the
/// picture does not shimmer as the trail grows.
pub(super) fn draw_ranges(n: usize, min_stride: usize) -> Vec<(usize, usize, usize)> {
    if n < 2 {
        return Vec::new();
    }
    let last = n - 1;
    let s = min_stride.max(1).next_power_of_two();
    let recent = RECENT_POINTS * s;
    if last <= recent + OLDER_SEGMENT_BUDGET * s {
        return vec![(0, s, last.div_ceil(s))];
    }
    let older = last - recent;
    let so = older
        .div_ceil(OLDER_SEGMENT_BUDGET)
        .next_power_of_two()
        .max(s);
    let split = older / so * so;
    vec![(0, so, split / so), (split, s, (last - split).div_ceil(s))]
}

/// The stride that makes a trail's segments about [`MIN_SEGMENT_PX`] long on
/// screen, from its drawn length in the world (m) and the size of a pixel (m).
pub(super) fn screen_stride(points: usize, world_length: f32, metres_per_pixel: f32) -> usize {
    if points < 2 || !(world_length > 0.0 && metres_per_pixel > 0.0) {
        return 1;
    }
    let px_per_segment = world_length / metres_per_pixel / (points - 1) as f32;
    let ratio = MIN_SEGMENT_PX / px_per_segment;
    if !ratio.is_finite() || ratio < 2.0 {
        return 1;
    }
    // The largest power of two not above the ratio.
    1 << (ratio.min(1e6) as usize).ilog2()
}

#[cfg(test)]
mod tests {
    use super::super::MAX_TRAIL_POINTS;
    use super::*;

    fn pts(n: usize) -> Vec<TrailPoint> {
        (0..n)
            .map(|i| TrailPoint {
                anchor: [i as f32, 0.0, 0.0],
                offset: [0.0, i as f32, 0.0],
            })
            .collect()
    }

    #[test]
    fn appending_uploads_only_the_tail() {
        let p = pts(10);
        assert_eq!(plan_upload(None, 1, &p[..5]), TrailUpload::Rebuild);
        let state = TrailState {
            generation: 1,
            uploaded: 5,
            last: Some(p[4]),
            capacity: 1024,
            anchor_length: 0.0,
            offset_length: 0.0,
        };
        assert_eq!(plan_upload(Some(&state), 1, &p[..5]), TrailUpload::Nothing);
        assert_eq!(
            plan_upload(Some(&state), 1, &p),
            TrailUpload::Tail { from: 5 }
        );
    }

    #[test]
    fn long_trails_draw_a_bounded_number_of_segments() {
        assert!(draw_ranges(1, 1).is_empty());
        assert_eq!(draw_ranges(10, 1), vec![(0, 1, 9)]);
        assert_eq!(draw_ranges(10, 4), vec![(0, 4, 3)]);
        for min_stride in [1, 2, 8] {
            for n in [20_000, 100_000, 1_000_000, MAX_TRAIL_POINTS] {
                let r = draw_ranges(n, min_stride);
                let segments: usize = r.iter().map(|d| d.2).sum();
                // The recent part starts at a multiple of the older stride: up to one
                // older step more than RECENT_POINTS.
                let slack = r[0].1 / min_stride;
                assert!(
                    segments <= RECENT_POINTS + OLDER_SEGMENT_BUDGET + slack,
                    "{n}: {r:?}"
                );
                assert!(segments <= 6 * 1024, "{n}: {r:?}");
                // The newest part is drawn at the screen stride, up to the last point.
                let (first, step, count) = r[r.len() - 1];
                assert_eq!(step, min_stride, "{n}: {r:?}");
                assert!(first + count * step >= n - 1, "{n}: {r:?}");
                assert!(first + (count - 1) * step < n - 1, "{n}: {r:?}");
                // The older part starts at 0 and ends where the recent part starts.
                assert_eq!(r[0].0, 0);
                if r.len() == 2 {
                    assert_eq!(r[0].1 * r[0].2, first, "{n}: {r:?}");
                    assert!(r[0].1.is_power_of_two() && r[0].1 >= step);
                }
            }
        }
    }

    #[test]
    fn segments_shorter_than_two_pixels_are_merged() {
        // 1001 points over 1000 px: 1 px each, so every 2nd point.
        assert_eq!(screen_stride(1001, 1.0, 0.001), 2);
        // 10 px each: all of them.
        assert_eq!(screen_stride(101, 1.0, 0.001), 1);
        // 0.1 px each: every 16th (the power of two under 20).
        assert_eq!(screen_stride(10_001, 1.0, 0.001), 16);
        assert_eq!(screen_stride(1, 1.0, 0.001), 1);
        assert_eq!(screen_stride(100, 0.0, 0.001), 1);
        assert_eq!(screen_stride(100, 1.0, f32::NAN), 1);
    }

    #[test]
    fn reset_shrink_change_or_overflow_rebuilds() {
        let p = pts(10);
        let state = TrailState {
            generation: 1,
            uploaded: 5,
            last: Some(p[4]),
            capacity: 8,
            anchor_length: 0.0,
            offset_length: 0.0,
        };
        // A new generation (reset).
        assert_eq!(plan_upload(Some(&state), 2, &p[..6]), TrailUpload::Rebuild);
        // Fewer points than uploaded.
        assert_eq!(plan_upload(Some(&state), 1, &p[..3]), TrailUpload::Rebuild);
        // The prefix changed although the generation did not.
        let mut q = p.clone();
        q[4].offset[0] = 9.0;
        assert_eq!(plan_upload(Some(&state), 1, &q[..6]), TrailUpload::Rebuild);
        // More points than the buffer holds.
        assert_eq!(plan_upload(Some(&state), 1, &p[..9]), TrailUpload::Rebuild);
        assert_eq!(
            plan_upload(Some(&state), 1, &p[..8]),
            TrailUpload::Tail { from: 5 }
        );
    }
}
