//! Units without a wrapping cylinder compute exactly what they computed before
//! wrapping existed: lengths, lengthening velocities, tendon forces, body
//! forces and moment arms of the test muscles at a fixed state, bit for bit,
//! against values recorded from the code before the wrap was added.

use super::common::*;
use muscle_sim::{MuscleData, MuscleOptions};
use skeleton::SplitMix64;

/// The figures compared: per unit its length, velocity, force and the sum of
/// its moment arms, then the six components of the summed body forces.
fn figures() -> Vec<f64> {
    let (skel, muscles) = humanoid(MuscleOptions::default());
    let mut rng = SplitMix64::new(2024);
    let root_nv = skel.bodies[0].joint.nv();
    let dq: Vec<f64> = (0..skel.nv)
        .map(|k| {
            if k < root_nv {
                0.0
            } else {
                rng.uniform(-0.4, 0.4)
            }
        })
        .collect();
    let mut q = vec![0.0; skel.nq];
    skeleton::integrate(&skel, &skel.neutral(), &dq, 1.0, &mut q);
    let mut v = vec![0.0; skel.nv];
    for x in v.iter_mut() {
        *x = rng.uniform(-1.0, 1.0);
    }
    let a = activations(&mut rng, muscles.len(), 0.0, 1.0);
    let mut md = MuscleData::new(&muscles);
    coordinate(&muscles, &mut md, &q, &v, &a);
    let c = muscle_sim::Coordination::of(&muscles, &md).unwrap();
    let mut out = Vec::new();
    for m in 0..muscles.len() {
        out.push(md.lengths()[m]);
        out.push(md.velocities()[m]);
        out.push(md.forces()[m]);
        out.push(c.moment_arms(m).iter().sum());
    }
    let mut total = [0.0; 6];
    for f in md.fext() {
        for k in 0..3 {
            total[k] += f.n[k];
            total[3 + k] += f.f[k];
        }
    }
    out.extend(total);
    out
}

/// `figures()` as recorded before wrapping cylinders were added (f64 bits).
const RECORDED: &[u64] = &[
    0x3fc97610726e0b30,
    0x3f9938513e3c2210,
    0x407354218a444090,
    0xbf9753297d60447e,
    0x3fe130a70b041247,
    0x3faf838a58abf010,
    0x40905c1613fc1685,
    0xbfb2fdbe6734ee41,
    0x3fdfca2d0492c56b,
    0xbfb0a6c7f9c75748,
    0x4063c682d4d28a99,
    0x3fb8e48b3e8fcb78,
    0x3fde0a83d2cda5b4,
    0xbfac4a0ae18d5a10,
    0x40962149c1d07ea8,
    0x3fba23d616e0a3ec,
    0x3fd140f9579e377c,
    0xbfa45c91c56fade0,
    0x4099be9a987e1d15,
    0x3fb205a0354404a2,
    0x3fd64083859fa576,
    0x3fa50399abb30b00,
    0x4081b3e4da3f0b5f,
    0xbfacf788a0bc5a19,
    0x3fd45c212cc96efe,
    0x3fa891cfbc7fdb10,
    0x4072985ad445f2db,
    0xbfb2cb09d17bc422,
    0x3fc9287640a46d24,
    0xbf9e038eb058c970,
    0x4076a1013c83bfd9,
    0x3fd2958627a2a1f5,
    0x3fd4c831fcf9287c,
    0x3f9b372e8f0114f0,
    0x40689324366d978e,
    0x3fa34e975b53a327,
    0x3fc2f21e388b0f2a,
    0x3fb6804c9510b600,
    0x40811b3ef1beee47,
    0x3fc5ab6aa276fbf2,
    0x3fc88478c7701f8e,
    0xbf91e5e650ad4fc0,
    0x4087fdf273aa0b87,
    0xbfa54b45c34caafc,
    0x3fe1ad9c9ccde968,
    0xbf8756f753254e00,
    0x4074e05379e7ea45,
    0xbfbe4be250d35679,
    0x3fdf64c787495581,
    0x3f6b99d606516b00,
    0x40620c81ba675bea,
    0x3fb93d90b482bbd0,
    0x3fdd10af1b183814,
    0xbf93983da4910bc0,
    0x40968f66ad846de2,
    0x3fbbb3f9bde493b1,
    0x3fd1c749bd15fd2f,
    0xbf82ebb96ac3b5e0,
    0x40862f95b1b0c677,
    0x3fad059ddcf11490,
    0x3fd5ace97c4ad420,
    0x3f7f0f3dfb13e980,
    0x405ec7bf2d3ba0cb,
    0xbfad7b76dba17733,
    0x3fd39dad69a3ec15,
    0x3f80504e2a4e9a80,
    0x406926fc5b3451a3,
    0xbfb507d79d88a458,
    0x3fca6df3ba05e127,
    0x3fc3e0488b3eeae2,
    0x40471281b9358454,
    0x3fb175fc2621f59b,
    0x3fd450b2acec2504,
    0xbf96fa40228776e0,
    0x407a6bdc7b8ba540,
    0x3fa76a55d118e987,
    0x3fc3edf9907587e3,
    0x3f89c0492835d3c0,
    0x40837dcf76cd5976,
    0xbfc8435d536542c4,
    0x405ffc01857192e1,
    0x403b14a31a272c21,
    0x4023f6f0f0731e0f,
    0xc0843fb94a69e023,
    0xc07586efdbeed0d5,
    0xc09138edff9a4897,
];

#[test]
fn units_without_a_wrap_are_bit_identical_to_before() {
    let now: Vec<u64> = figures().iter().map(|x| x.to_bits()).collect();
    if now != RECORDED {
        let list: Vec<String> = now.iter().map(|b| format!("0x{b:016x}")).collect();
        panic!(
            "figures differ from the recording; now:\n{}",
            list.join(",\n")
        );
    }
}
