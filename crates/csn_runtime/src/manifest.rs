//! The CSN manifest: which networks form the cascade, their domains and edges.
//!
//! ```json
//! { "format": "gaitnet-csn", "contract_version": 2,
//!   "networks": [
//!     { "name": "base", "policy": "base.onnx", "children": [], "muscle": "base.muscle.onnx" },
//!     { "name": "ankle", "policy": "ankle.onnx", "children": ["base"],
//!       "muscles": ["L_Soleus", "R_Soleus"], "muscle": "ankle.muscle.onnx" } ] }
//! ```
//!
//! Versions: 1, the policies only; 2 adds the optional per-network `muscle`,
//! the node's muscle regression network ([`crate::muscle_net`] contract),
//! given for every network or for none. Version-1 manifests load unchanged;
//! `muscle` in one is an error. Paths are relative to the manifest. Networks are listed children first;
//! `muscles` names the units whose conditions the network sees and varies
//! (its domain; gait conditions are always part of it). Each policy must
//! follow the ONNX contract ([`crate::onnx`]) with the state dimension of its
//! domain in and `actuated DoFs + 1` (+ 1 for β when it has children) out.

use crate::conditions::Domain;
use crate::config::Actuation;
use crate::csn::{Confidence, Csn, Node};
use crate::muscle_net::MuscleNetworks;
use crate::onnx::OnnxNetwork;
use crate::state::StateLayout;
use std::path::{Path, PathBuf};

/// The shipped policy of an actuation mode on the shipped model, if the
/// data directory ([`crate::data`]) has it: muscle mode
/// `policies/gaitnet/csn.json` (the GaitNet base network π⁰ with its
/// muscle regression network), torque mode `policies/torque/csn.json`
/// (`python_train/runs/README.md` tells how each was trained).
pub fn shipped_policy(actuation: Actuation) -> Option<PathBuf> {
    let folder = match actuation {
        Actuation::Muscles => "gaitnet",
        Actuation::Torques => "torque",
    };
    crate::data::find(&format!("policies/{folder}/csn.json"))
}

/// A cascade loaded from a manifest, with each network's domain.
pub struct LoadedCsn {
    /// The cascade.
    pub csn: Csn,
    /// Domain of each node, in node order.
    pub domains: Vec<Domain>,
}

/// Resolves an optional JSON list of names against `known`; the error is
/// `Some(message)` for an unknown name and `None` when the value is not a list of strings.
fn indices(
    list: Option<&serde_json::Value>,
    known: &[String],
    unknown: impl Fn(&str) -> ManifestError,
) -> Result<Vec<usize>, Option<ManifestError>> {
    let Some(list) = list else { return Ok(vec![]) };
    list.as_array()
        .ok_or(None)?
        .iter()
        .map(|v| {
            let name = v.as_str().ok_or(None)?;
            known
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| Some(unknown(name)))
        })
        .collect()
}

/// A manifest that cannot be read or loaded; the message names the file and,
/// where there is one, the entry (`manifest` or the network).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ManifestError {
    /// The file as a whole: unreadable, invalid JSON, or the cascade it forms.
    #[error("{file}: {message}")]
    File {
        /// The manifest's path.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// A field of the manifest or of one of its networks.
    #[error("{file}: {entry}: {message}")]
    Entry {
        /// The manifest's path.
        file: String,
        /// `manifest` or the network (`networks[i]`, `network 'name'`).
        entry: String,
        /// What is wrong, with the field and value.
        message: String,
    },
}

impl ManifestError {
    fn file(file: &str, message: String) -> Self {
        ManifestError::File {
            file: file.to_string(),
            message,
        }
    }

    fn entry(file: &str, entry: &str, message: String) -> Self {
        ManifestError::Entry {
            file: file.to_string(),
            entry: entry.to_string(),
            message,
        }
    }
}

/// The newest manifest version this runtime reads (it reads 1 ..= this).
pub const MANIFEST_VERSION: u64 = 2;

/// One network entry of a manifest, its fields checked for type.
struct Entry {
    entry: String,
    name: String,
    policy: String,
    children: Option<serde_json::Value>,
    muscles: Option<serde_json::Value>,
    muscle: Option<String>,
}

/// Reads `path`, checks format and version, and returns the file name for
/// messages and the network entries.
fn read_entries(path: &Path) -> Result<(String, Vec<Entry>), ManifestError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ManifestError::file(&file, format!("cannot read: {e}")))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| ManifestError::file(&file, format!("invalid JSON: {e}")))?;
    let field = |obj: &serde_json::Value, key: &str, entry: &str| {
        obj.get(key)
            .cloned()
            .ok_or_else(|| ManifestError::entry(&file, entry, format!("missing field `{key}`")))
    };
    if field(&v, "format", "manifest")? != "gaitnet-csn" {
        return Err(ManifestError::entry(
            &file,
            "manifest",
            "field `format` must be \"gaitnet-csn\"".to_string(),
        ));
    }
    let version = field(&v, "contract_version", "manifest")?
        .as_u64()
        .ok_or_else(|| {
            ManifestError::entry(
                &file,
                "manifest",
                "`contract_version` must be an integer".to_string(),
            )
        })?;
    if !(1..=MANIFEST_VERSION).contains(&version) {
        return Err(ManifestError::entry(
            &file,
            "manifest",
            format!(
                "contract_version {version} is not supported (this runtime reads versions 1 to {MANIFEST_VERSION})"
            ),
        ));
    }
    let networks = field(&v, "networks", "manifest")?;
    let networks = networks.as_array().ok_or_else(|| {
        ManifestError::entry(&file, "manifest", "`networks` must be a list".to_string())
    })?;
    let mut entries = vec![];
    for (i, net) in networks.iter().enumerate() {
        let entry = format!("networks[{i}]");
        let name = field(net, "name", &entry)?
            .as_str()
            .ok_or_else(|| {
                ManifestError::entry(&file, &entry, "`name` must be a string".to_string())
            })?
            .to_string();
        let entry = format!("network '{name}'");
        let policy = field(net, "policy", &entry)?
            .as_str()
            .ok_or_else(|| {
                ManifestError::entry(&file, &entry, "`policy` must be a file name".to_string())
            })?
            .to_string();
        let muscle = match net.get("muscle") {
            None => None,
            Some(_) if version < 2 => {
                return Err(ManifestError::entry(
                    &file,
                    &entry,
                    format!("field `muscle` needs contract_version 2, the manifest has {version}"),
                ));
            }
            Some(m) => Some(
                m.as_str()
                    .ok_or_else(|| {
                        ManifestError::entry(
                            &file,
                            &entry,
                            format!("`muscle` must be a file name, got {m}"),
                        )
                    })?
                    .to_string(),
            ),
        };
        entries.push(Entry {
            entry,
            name,
            policy,
            children: net.get("children").cloned(),
            muscles: net.get("muscles").cloned(),
            muscle,
        });
    }
    if let (Some(with), Some(without)) = (
        entries.iter().find(|e| e.muscle.is_some()),
        entries.iter().find(|e| e.muscle.is_none()),
    ) {
        return Err(ManifestError::entry(
            &file,
            &without.entry,
            format!(
                "no field `muscle`, but {} has one (give every network a muscle network, or none)",
                with.entry
            ),
        ));
    }
    Ok((file, entries))
}

/// Loads `path`; `model` and `unit_names` give the state and action sizes and
/// resolve muscle names; each network runs with `threads` intra-op threads.
/// Muscle networks, if listed, are loaded by [`load_muscle_networks`].
pub fn load_csn(
    path: &Path,
    model: &skeleton::Model,
    unit_names: &[String],
    threads: usize,
) -> Result<LoadedCsn, ManifestError> {
    let (file, entries) = read_entries(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let n_act = model.n_actuated();
    let (mut nodes, mut domains, mut names): (Vec<Node>, Vec<Domain>, Vec<String>) =
        (vec![], vec![], vec![]);
    for Entry {
        entry,
        name,
        policy,
        children,
        muscles,
        ..
    } in entries
    {
        let children = indices(children.as_ref(), &names, |c| {
            ManifestError::entry(
                &file,
                &entry,
                format!("child '{c}' is not listed before it"),
            )
        })
        .map_err(|e| {
            e.unwrap_or_else(|| {
                ManifestError::entry(
                    &file,
                    &entry,
                    "`children` must be a list of names".to_string(),
                )
            })
        })?;
        let muscles = indices(muscles.as_ref(), unit_names, |m| {
            ManifestError::entry(&file, &entry, format!("unknown muscle unit '{m}'"))
        })
        .map_err(|e| {
            e.unwrap_or_else(|| {
                ManifestError::entry(
                    &file,
                    &entry,
                    "`muscles` must be a list of unit names".to_string(),
                )
            })
        })?;
        let domain = Domain {
            muscles,
            ..Domain::gait_only()
        };
        if let Some(c) = crate::capacity::covering_child(&domain, &children, &domains) {
            return Err(ManifestError::entry(
                &file,
                &entry,
                never_confident(&names[c]),
            ));
        }
        let n_in = StateLayout::new(model.nbodies(), n_act, domain.muscles.len()).dim();
        let n_out = n_act + 1 + usize::from(!children.is_empty());
        let net = OnnxNetwork::load(&dir.join(&policy), n_in, n_out, threads)
            .map_err(|e| ManifestError::entry(&file, &entry, e.to_string()))?;
        nodes.push(Node {
            name: name.clone(),
            children,
            policy: Box::new(net),
        });
        domains.push(domain);
        names.push(name);
    }
    let csn = Csn::new(nodes, n_act, Confidence::default())
        .map_err(|e| ManifestError::file(&file, e.to_string()))?;
    Ok(LoadedCsn { csn, domains })
}

/// Why a network whose child `child` varies every muscle unit it varies is
/// refused: its confidence would be 0 in every state.
pub fn never_confident(child: &str) -> String {
    format!(
        "varies no muscle unit beyond its child '{child}', so its confidence is 0 in every state \
         (Algorithm 1's capacity distance to the nearest child): let it subsume a network that \
         does not vary its units, e.g. the base"
    )
}

/// True when every network of the manifest `path` lists a muscle network
/// (what [`load_muscle_networks`] needs).
pub fn lists_muscle_networks(path: &Path) -> Result<bool, ManifestError> {
    Ok(read_entries(path)?.1.iter().all(|e| e.muscle.is_some()))
}

/// The muscle networks of the manifest `path` in node order, checked against
/// `muscles` (packed input and unit count, [`crate::muscle_net`]); an error
/// when the manifest lists none.
pub fn load_muscle_networks(
    path: &Path,
    muscles: &muscle_sim::MuscleModel,
    threads: usize,
) -> Result<MuscleNetworks, ManifestError> {
    let (file, entries) = read_entries(path)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut networks: Vec<Box<dyn crate::csn::Network>> = vec![];
    for e in &entries {
        let Some(muscle) = &e.muscle else {
            return Err(ManifestError::file(
                &file,
                "lists no muscle networks (field `muscle` of each network, contract_version 2): the network coordinator needs them"
                    .to_string(),
            ));
        };
        let net = crate::muscle_net::load(&dir.join(muscle), muscles, threads).map_err(|err| {
            ManifestError::entry(&file, &e.entry, format!("muscle network: {err}"))
        })?;
        networks.push(Box::new(net));
    }
    MuscleNetworks::new(networks).map_err(|e| ManifestError::file(&file, e.to_string()))
}
