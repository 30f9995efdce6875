"""One conversation to watch: a fresh (unaware) agent plays one rearrangement task while the Panda really
moves (executed mode: IK and friction grasps under MuJoCo physics), recorded as captioned frames and an
animated GIF (``itl episode``).

Frames are rendered from the ``bird`` view (the arm is visible) every ``frame_every`` simulated seconds
while the arm moves, and held for a moment at every utterance; the caption band shows the last lines of
the conversation.  Kinematic mode (``executed=False``) records only the frames at utterances.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

from itl.errors import ItlError
from itl.interaction.tasks import Stream

CAPTION_LINES = 4
WIDTH = 320


@dataclass
class Recorder:
    """Frames with the conversation as captions."""

    env: object  # itl_sims.env.TabletopEnv
    view: str = "bird"
    frame_every: float = 0.5
    width: int = WIDTH
    lines: list[str] = field(default_factory=list)
    frames: list[np.ndarray] = field(default_factory=list)
    durations: list[float] = field(default_factory=list)  # seconds each frame is shown
    _last: float = -1e9

    def on_step(self, sim_time: float) -> None:
        if sim_time - self._last >= self.frame_every:
            self._last = sim_time
            self.snap(0.12)

    def on_turn(self, speaker: str, text: str, reward: float, info: dict) -> None:
        who = "Teacher" if speaker == "teacher" else "Robot"
        self.lines.append(f"{who}: {text}")
        self.snap(1.4)

    def snap(self, duration: float) -> None:
        image = self.env.render(self.view)
        h, w = image.shape[:2]
        image = cv2.resize(image, (self.width, round(h * self.width / w)), interpolation=cv2.INTER_AREA)
        self.frames.append(self._caption(image))
        self.durations.append(duration)

    def _caption(self, image: np.ndarray) -> np.ndarray:
        wrapped: list[str] = []
        for line in self.lines:
            wrapped += textwrap.wrap(line, 52) or [""]
        wrapped = wrapped[-CAPTION_LINES:]
        band = np.full((14 * CAPTION_LINES + 8, image.shape[1], 3), 255, dtype=np.uint8)
        for i, line in enumerate(wrapped):
            cv2.putText(band, line.encode("ascii", "replace").decode(), (4, 16 + 14 * i), cv2.FONT_HERSHEY_SIMPLEX,
                        0.36, (20, 20, 20), 1, cv2.LINE_AA)
        return np.vstack([image, band])

    def write(self, out: Path) -> Path:
        """frames/frame_NNNN.png, conversation.txt and episode.gif."""
        import imageio.v3 as iio

        frames_dir = out / "frames"
        frames_dir.mkdir(parents=True, exist_ok=True)
        for i, f in enumerate(self.frames):
            cv2.imwrite(str(frames_dir / f"frame_{i:04d}.png"), np.ascontiguousarray(f[..., ::-1]))
        (out / "conversation.txt").write_text("\n".join(self.lines) + "\n")
        gif = out / "episode.gif"
        iio.imwrite(gif, np.stack(self.frames), duration=[round(1000 * d) for d in self.durations], loop=0)
        return gif


def blocks_stream(seed: int, mode: str) -> Stream:
    from itl.interaction.move_tasks import sample_move_task
    from itl.interaction.scenes import simulated_world_factory

    factory = simulated_world_factory(mode=mode)
    rng = np.random.default_rng([seed, 7])
    for _ in range(50):
        world = factory(0, int(rng.integers(2**31 - 1)), int(rng.integers(5, 8)))
        task = sample_move_task(world, 0, rng, 0.7)
        if task is not None:
            return Stream({0: world}, [task])
    raise ItlError(f"seed {seed}: no feasible move task found in 50 scenes")


def fruit_stream(seed: int, mode: str) -> Stream:
    from itl.experiments.protocols.fruit import ENVIRONMENTS, put_granny_smiths
    from itl.interaction.move_tasks import PutTask
    from itl.interaction.scenes import fruit_world
    from itl.language.lexicon import Lexicon

    layout, varieties = ENVIRONMENTS[seed % len(ENVIRONMENTS)]
    world = fruit_world(0, layout, varieties, mode=mode)
    return Stream({0: world}, [PutTask.put(0, 0, put_granny_smiths(), Lexicon.default("fruit"))])


def run_episode(domain: str, seed: int, out: str | Path, executed: bool = True, agent_name: str = "sem",
                view: str = "bird", questions: str = "eig") -> dict:
    """Play one task and write the recording; returns a summary (task, reward, frames, GIF path)."""
    from itl.dialogue.costs import Costs
    from itl.experiments.protocols.fruit import FruitConfig
    from itl.experiments.protocols.rearrangement import RearrangementConfig, play, question_policy, texture_priors
    from itl.interaction.agent import Agent
    from itl.interaction.env import make_env
    from itl.interaction.teacher import SimulatedTeacher
    from itl.language.lexicon import Lexicon

    if domain not in ("blocks", "fruit"):
        raise ItlError(f"--domain must be blocks or fruit, not {domain!r}")
    mode = "executed" if executed else "kinematic"
    stream = blocks_stream(seed, mode) if domain == "blocks" else fruit_stream(seed, mode)
    world = stream.worlds[0]
    sim = world.simulator
    recorder = Recorder(sim, view=view)
    if executed:
        sim.step_hook = recorder.on_step
    config = (FruitConfig if domain == "fruit" else RearrangementConfig)(agents=(agent_name,), questions=questions)
    costs = Costs(config.c_point, config.c_ref)
    agent = Agent.make(agent_name, priors=texture_priors("default") if domain == "blocks" else {},
                       questions=question_policy(config, 0, agent_name))
    env = make_env(stream, SimulatedTeacher(), costs=costs, restore=False)
    lexicon = Lexicon.default(domain)
    try:
        scores, _, _ = play(agent, env, lexicon, on_turn=recorder.on_turn, f1=config.f1)
    finally:
        sim.step_hook = None
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    gif = recorder.write(out)
    return {"task": stream.tasks[0].text, "reward": scores["reward"], "correct": scores["correct"],
            "attempts": scores["attempts"], "frames": len(recorder.frames), "gif": str(gif),
            "bytes": gif.stat().st_size}
