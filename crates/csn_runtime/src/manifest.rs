//! The CSN manifest: which networks form the cascade, their domains and edges.
//!
//! ```json
//! { "format": "gaitnet-csn", "contract_version": 1,
//!   "networks": [
//!     { "name": "base", "policy": "base.onnx", "children": [] },
//!     { "name": "ankle", "policy": "ankle.onnx", "children": ["base"],
//!       "muscles": ["L_Soleus", "R_Soleus"] } ] }
//! ```
//!
//! Paths are relative to the manifest. Networks are listed children first;
//! `muscles` names the units whose conditions the network sees and varies
//! (its domain; gait conditions are always part of it). Each policy must
//! follow the ONNX contract ([`crate::onnx`]) with the state dimension of its
//! domain in and `actuated DoFs + 1` (+ 1 for β when it has children) out.

use crate::conditions::Domain;
use crate::csn::{Confidence, Csn, Node};
use crate::onnx::{CONTRACT_VERSION, OnnxNetwork};
use crate::state::StateLayout;
use std::path::Path;

/// A cascade loaded from a manifest, with each network's domain.
pub struct LoadedCsn {
    /// The cascade.
    pub csn: Csn,
    /// Domain of each node, in node order.
    pub domains: Vec<Domain>,
}

/// Resolves an optional JSON list of names against `known`; the error is
/// `Some(message)` for an unknown name and `None` when the value is not a list of strings.
fn indices(list: Option<&serde_json::Value>, known: &[String], unknown: impl Fn(&str) -> String) -> Result<Vec<usize>, Option<String>> {
    let Some(list) = list else { return Ok(vec![]) };
    list.as_array()
        .ok_or(None)?
        .iter()
        .map(|v| {
            let name = v.as_str().ok_or(None)?;
            known.iter().position(|n| n == name).ok_or_else(|| Some(unknown(name)))
        })
        .collect()
}

/// Loads `path`; `model` and `unit_names` give the state and action sizes and
/// resolve muscle names; each network runs with `threads` intra-op threads.
pub fn load_csn(path: &Path, model: &skeleton::Model, unit_names: &[String], threads: usize) -> Result<LoadedCsn, String> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{file}: invalid JSON: {e}"))?;
    let field = |obj: &serde_json::Value, key: &str, entry: &str| obj.get(key).cloned().ok_or_else(|| format!("{file}: {entry}: missing field `{key}`"));
    if field(&v, "format", "manifest")? != "gaitnet-csn" {
        return Err(format!("{file}: manifest: field `format` must be \"gaitnet-csn\""));
    }
    let version = field(&v, "contract_version", "manifest")?.as_u64().ok_or_else(|| format!("{file}: manifest: `contract_version` must be an integer"))?;
    if version != u64::from(CONTRACT_VERSION) {
        return Err(format!("{file}: manifest: contract_version {version} is not supported (this runtime checks version {CONTRACT_VERSION})"));
    }
    let networks = field(&v, "networks", "manifest")?;
    let networks = networks.as_array().ok_or_else(|| format!("{file}: manifest: `networks` must be a list"))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let n_act = model.n_actuated();
    let (mut nodes, mut domains, mut names): (Vec<Node>, Vec<Domain>, Vec<String>) = (vec![], vec![], vec![]);
    for (i, net) in networks.iter().enumerate() {
        let entry = format!("networks[{i}]");
        let name = field(net, "name", &entry)?.as_str().ok_or_else(|| format!("{file}: {entry}: `name` must be a string"))?.to_string();
        let entry = format!("network '{name}'");
        let policy = field(net, "policy", &entry)?.as_str().ok_or_else(|| format!("{file}: {entry}: `policy` must be a file name"))?.to_string();
        let children = indices(net.get("children"), &names, |c| format!("{file}: {entry}: child '{c}' is not listed before it")).map_err(|e| e.unwrap_or_else(|| format!("{file}: {entry}: `children` must be a list of names")))?;
        let muscles = indices(net.get("muscles"), unit_names, |m| format!("{file}: {entry}: unknown muscle unit '{m}'")).map_err(|e| e.unwrap_or_else(|| format!("{file}: {entry}: `muscles` must be a list of unit names")))?;
        let n_in = StateLayout::new(model.nbodies(), n_act, muscles.len()).dim();
        let n_out = n_act + 1 + usize::from(!children.is_empty());
        let net = OnnxNetwork::load(&dir.join(&policy), n_in, n_out, threads).map_err(|e| format!("{file}: {entry}: {e}"))?;
        nodes.push(Node { name: name.clone(), children, policy: Box::new(net) });
        domains.push(Domain { muscles, ..Domain::gait_only() });
        names.push(name);
    }
    let csn = Csn::new(nodes, n_act, Confidence::default()).map_err(|e| format!("{file}: {e}"))?;
    Ok(LoadedCsn { csn, domains })
}
