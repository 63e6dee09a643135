//! The frame's pass graph: which pass holds whose resources in its bind groups, and whose output
//! it reads. [`plan`] turns what changed in a prepare (a pass's own key, a reallocation) into
//! what rebinds and what runs, so `SkyRenderer::prepare` walks one table instead of if-chains,
//! and [`UpdateReport`](super::UpdateReport) says what the table decided.

use crate::scene::SkyParams;

/// A pass of the frame, in the order a prepare records them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Node {
    /// The scattering LUTs (`passes::luts`), keyed by their baker on the atmosphere.
    Luts,
    /// The cloud texture (`passes::clouds::bake`), keyed on the noise settings.
    Clouds,
    /// The sky slice (`passes::frame::sky_slice`).
    Slice,
    /// The meter (`passes::frame::meter`).
    Meter,
    /// The panorama (`passes::frame::panorama`).
    Panorama,
    /// The aerial-perspective volume (`passes::frame::aerial`).
    Aerial,
    /// The mix of the cloud layers (`passes::clouds::mix`), run by the frame's drift.
    CloudMix,
    /// The dome's bind group (`passes::frame::sky_dome`), drawn per view; the lighting pass
    /// reads the sky through it.
    Dome,
}

/// One pass of the graph.
pub(crate) struct Pass {
    pub(crate) node: Node,
    /// The passes whose textures or buffers its bind groups hold: when one of them is
    /// reallocated or rebinds (which may reallocate its outputs), this one rebinds.
    pub(crate) binds: &'static [Node],
    /// The passes whose output it reads: when one of them runs, this one runs after it.
    pub(crate) reads: &'static [Node],
    /// What its own output depends on, where the renderer keys it (the bakers key the LUTs and
    /// the clouds themselves; the mix and the dome follow the frame).
    pub(crate) key: Option<fn(&SkyParams) -> SkyParams>,
}

/// What the air (the slice, the meter, the panorama, the aerial volume) depends on: the scene
/// without its clouds, their plane and the stars, which only the dome's fragment shader reads.
fn air_key(p: &SkyParams) -> SkyParams {
    let mut key = p.clone();
    key.clouds = crate::clouds::Clouds::default();
    key.render.cloud_height = 0.0;
    key.render.cloud_tile = 0.0;
    key.render.star_brightness = 0.0;
    key.enu_from_icrs = glam::DMat3::IDENTITY;
    key.render.premix_clouds = false;
    key
}

use Node::{Aerial, CloudMix, Clouds, Dome, Luts, Meter, Panorama, Slice};

/// The graph, in recording order: every pass names only passes before it.
pub(crate) const GRAPH: [Pass; 8] = [
    Pass {
        node: Luts,
        binds: &[],
        reads: &[],
        key: None,
    },
    Pass {
        node: Clouds,
        binds: &[],
        reads: &[],
        key: None,
    },
    Pass {
        node: Slice,
        binds: &[Luts],
        reads: &[Luts],
        key: Some(air_key),
    },
    Pass {
        node: Meter,
        binds: &[Luts, Slice],
        reads: &[Slice],
        key: Some(air_key),
    },
    Pass {
        node: Panorama,
        binds: &[Luts, Slice, Meter],
        reads: &[Slice, Meter],
        key: Some(air_key),
    },
    Pass {
        node: Aerial,
        binds: &[Luts, Meter],
        reads: &[Luts, Meter],
        key: Some(air_key),
    },
    Pass {
        node: CloudMix,
        binds: &[Clouds],
        reads: &[Clouds],
        key: None,
    },
    Pass {
        node: Dome,
        binds: &[Luts, Slice, Clouds, Panorama, CloudMix, Meter],
        reads: &[],
        key: None,
    },
];

/// A set of nodes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Nodes(u16);

impl Nodes {
    pub(crate) fn with(self, node: Node) -> Self {
        Self(self.0 | 1 << node as u16)
    }

    pub(crate) fn with_if(self, node: Node, on: bool) -> Self {
        if on {
            self.with(node)
        } else {
            self
        }
    }

    pub(crate) fn has(self, node: Node) -> bool {
        self.0 & (1 << node as u16) != 0
    }
}

/// What a prepare does: the passes that rebind and those that run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Plan {
    pub(crate) rebind: Nodes,
    pub(crate) run: Nodes,
}

/// The passes whose own key changed (or whose baker baked) and those whose outputs were
/// reallocated, carried through the graph: a pass rebinds when it or a pass it binds was
/// reallocated or rebinds; it runs when its key changed, its outputs are new, or a pass it reads
/// runs.
pub(crate) fn plan(changed: Nodes, reallocated: Nodes) -> Plan {
    let mut p = Plan::default();
    for pass in &GRAPH {
        let n = pass.node;
        let moved = |m: Node| reallocated.has(m) || p.rebind.has(m);
        p.rebind = p.rebind.with_if(
            n,
            reallocated.has(n) || pass.binds.iter().any(|&b| moved(b)),
        );
        let read = pass.reads.iter().any(|&r| p.run.has(r));
        p.run = p
            .run
            .with_if(n, changed.has(n) || reallocated.has(n) || read);
    }
    p
}

/// The passes whose key differs between two resolved scenes (all keyed ones before the first
/// prepare, `before` None).
pub(crate) fn changed_keys(before: Option<&SkyParams>, after: &SkyParams) -> Nodes {
    GRAPH
        .iter()
        .fold(Nodes::default(), |set, pass| match pass.key {
            Some(key) => set.with_if(pass.node, before.is_none_or(|b| key(b) != key(after))),
            None => set,
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_pass_names_only_passes_before_it() {
        for (i, pass) in GRAPH.iter().enumerate() {
            assert_eq!(pass.node as usize, i, "{:?} is out of place", pass.node);
            for &n in pass.binds.iter().chain(pass.reads) {
                assert!(
                    (n as usize) < i,
                    "{:?} names {n:?}, recorded after it",
                    pass.node
                );
            }
        }
    }

    #[test]
    fn new_luts_rebind_and_run_all_the_air_and_regroup_the_dome() {
        let p = plan(Nodes::default().with(Luts), Nodes::default().with(Luts));
        for n in [Slice, Meter, Panorama, Aerial, Dome] {
            assert!(p.rebind.has(n), "{n:?} rebinds");
        }
        for n in [Slice, Meter, Panorama, Aerial] {
            assert!(p.run.has(n), "{n:?} runs");
        }
        assert!(!p.rebind.has(CloudMix) && !p.run.has(CloudMix) && !p.run.has(Clouds));
    }

    #[test]
    fn a_rebake_into_the_same_textures_runs_the_air_and_rebinds_nothing() {
        let p = plan(Nodes::default().with(Luts), Nodes::default());
        assert_eq!(p.rebind, Nodes::default());
        assert!([Slice, Meter, Panorama, Aerial]
            .iter()
            .all(|&n| p.run.has(n)));
    }

    #[test]
    fn a_new_cloud_texture_touches_no_air() {
        let p = plan(Nodes::default().with(Clouds), Nodes::default().with(Clouds));
        assert!(p.rebind.has(CloudMix) && p.rebind.has(Dome) && p.run.has(CloudMix));
        for n in [Slice, Meter, Panorama, Aerial] {
            assert!(!p.rebind.has(n) && !p.run.has(n), "{n:?}");
        }
    }

    #[test]
    fn a_resized_panorama_runs_itself_and_regroups_the_dome_only() {
        let p = plan(Nodes::default(), Nodes::default().with(Panorama));
        assert!(p.run.has(Panorama) && p.rebind.has(Dome));
        assert!(!p.run.has(Slice) && !p.run.has(Meter) && !p.run.has(Aerial));
    }

    #[test]
    fn clouds_alone_change_no_air_key() {
        let a = SkyParams::default();
        let mut b = a.clone();
        b.clouds.cover = 0.9;
        b.render.star_brightness = 3.0;
        assert_eq!(changed_keys(Some(&a), &b), Nodes::default());
        b.sun.zenith = 87.0;
        let changed = changed_keys(Some(&a), &b);
        assert!([Slice, Meter, Panorama, Aerial]
            .iter()
            .all(|&n| changed.has(n)));
        assert_eq!(changed_keys(None, &a), changed);
    }
}
