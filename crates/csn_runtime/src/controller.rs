//! A controller loaded from a CSN manifest the one way every front end
//! loads it (the command line, the viewer, the Python module): the cascade
//! of policies with each network's domain, and, where the coordination asks
//! for them, the manifest's muscle networks.

use crate::manifest::{
    LoadedCsn, ManifestError, lists_muscle_networks, load_csn, load_muscle_networks,
};
use crate::muscle_net::MuscleNetworks;
use muscle_sim::MuscleModel;
use skeleton::Model;
use std::path::{Path, PathBuf};

/// Who coordinates the muscles under a loaded controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coordination {
    /// The exact coordination QP; the manifest's muscle networks are not loaded.
    ExactQp,
    /// The manifest's muscle networks; an error when it lists none.
    Network,
    /// The manifest's muscle networks where it lists them, else the exact QP.
    NetworkWhereListed,
}

/// A cascade of policies and its muscle networks, from one manifest.
pub struct Controller {
    /// The manifest it was loaded from.
    pub manifest: PathBuf,
    /// The cascade, with each network's domain.
    pub cascade: LoadedCsn,
    /// The muscle networks, when the coordination uses them (hand them to
    /// [`crate::Env::set_muscle_networks`]).
    pub muscle_networks: Option<MuscleNetworks>,
}

impl Controller {
    /// Loads `manifest` for `model` with `muscles`, which resolve the networks'
    /// muscle units (`None`: a model without muscles, whose networks may name
    /// none, and no muscle networks whatever `coordination` says; torque mode on
    /// a muscle model passes its muscles with [`Coordination::ExactQp`], as its
    /// children's confidences need them); each network runs with `threads`
    /// intra-op threads. Errors name the manifest, the network and the file.
    pub fn load(
        manifest: &Path,
        model: &Model,
        muscles: Option<&MuscleModel>,
        coordination: Coordination,
        threads: usize,
    ) -> Result<Controller, ManifestError> {
        let unit_names: Vec<String> = muscles.map_or_else(Vec::new, |m| m.unit_names());
        let cascade = load_csn(manifest, model, &unit_names, threads)?;
        let muscle_networks = match (coordination, muscles) {
            (Coordination::ExactQp, _) | (_, None) => None,
            (Coordination::Network, Some(m)) => Some(load_muscle_networks(manifest, m, threads)?),
            (Coordination::NetworkWhereListed, Some(m)) => match lists_muscle_networks(manifest)? {
                true => Some(load_muscle_networks(manifest, m, threads)?),
                false => None,
            },
        };
        Ok(Controller {
            manifest: manifest.to_path_buf(),
            cascade,
            muscle_networks,
        })
    }
}
