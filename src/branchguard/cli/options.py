"""Options several commands share: one definition and one help text each."""

import typer

from branchguard.runtime.options import EdgeOptions

EDGE_DEFAULTS = _EDGE = EdgeOptions()
# the edge's verification options (runtime/options.py), for every command that runs an edge
VERIFY = typer.Option(_EDGE.verify, help="Branches recomputed and compared per frame (K; "
                      "0: no verification).")
ON_ALARM = typer.Option(_EDGE.on_alarm, help="On an alarm or a lost link: watch (the "
                        "onboard Frontnet's pose, source 'watch': for a drone that holds "
                        "position and turns to it), fallback (Frontnet's pose, to go on "
                        "following) or hover (no pose: hold position).")
DEADLINE_MS = typer.Option(_EDGE.deadline_ms, help="A reply later than this many ms after "
                           "sending T counts as a lost link.")
RECOVERY_FRAMES = typer.Option(_EDGE.recovery_frames, help="Verified frames after the last "
                               "alarm before trust returns.")
# what the fog and the edge both take
ENGINE_THREADS = typer.Option(1, help="Engine threads (BLAS, OpenMP, torch, Numba).")
MAX_PAYLOAD = typer.Option(1 << 20, help="Largest message payload in bytes.")
TRANSPORT = typer.Option("tcp", help="tcp, or cpx: messages in CPX packets as the AI-deck's "
                                     "Wi-Fi carries them (docs/protocol.md s. 11).")

ARCH = typer.Option("mbv2", help="mbv2 (multi-branch MobileNetV2) or frontnet.")
BRANCHES = typer.Option(8, help="mbv2: number of branches N.")
TRUNK_CUT = typer.Option(3, help="mbv2: trunk cut ID 0..7 (docs/models.md).")
HEAD_CUT = typer.Option(8, help="mbv2: head cut ID 1..8, after the trunk cut.")
BRANCH_WIDTH = typer.Option("budget", help="mbv2: budget (~1/N of the MACs each) or split "
                                           "(C/N).")
FRONTNET_CONFIG = typer.Option("160x32", help="frontnet: 160x32, 160x16 or 80x32.")

PREDICTOR_HELP = ("mocap (ground truth + noise), frontnet (onboard), mbv2 (the split system), "
                  "synthetic (no network: the truth at a chosen latency, noise and view; "
                  "--synthetic).")
PATH_HELP = ("The subject's path: follow (of increasing difficulty), follow-mirror (left and "
             "right swapped), stand, or a .toml / .json path file (docs/flight.md).")
FEEDFORWARD_HELP = ("Velocity feed-forward: subject (nanocockpit: the subject's velocity) or "
                    "target (the target's own, with the turn of the 1.5 m arm; docs/flight.md).")
LOST_HELP = ("With no pose for 750 ms: hover (nanocockpit: hold position) or search (hold "
             "position and turn towards where the subject was last seen; not nanocockpit's; "
             "an alarm still hovers; docs/flight.md).")
POSE_TIME_HELP = ("When the follow-me filters take a pose: arrival (nanocockpit: when it "
                  "arrives) or capture (at its image's time, then extrapolated to now: the "
                  "link's latency compensated; not nanocockpit's; docs/flight.md).")
WORLD_HELP = ("plain: flat grey surfaces in the first world; textured: patterned floor, "
              "walls, clutter and clothes from a texture bank no training set shows; "
              "textured:C the same patterns at contrast C in (0, 1]; lab: a held-out person "
              "in the held-out lab lab-c through the AI-deck camera model; lab:train, a "
              "training person in a training-materials hall; lab-mesh and lab-mesh:train "
              "the same with synth-6's mesh people; lab-7 and lab-7:train the same through "
              "synth-7's camera (docs/flight.md).")
GEOFENCE_HELP = ("Keep the drone this many metres inside the room's walls (its target clamped, "
                 "its speed towards a wall capped); 0: off, as nanocockpit; not nanocockpit's; "
                 "docs/flight.md.")
