import imageio.v3 as iio
import numpy as np
import pytest

from sim import Control, OceanWorld
from sim.pictures import OBJECT_RGB, REGION_RGB, main, map_image, save_png, save_video


def test_map_shows_regions_objects_and_trajectory(tmp_path):
    world = OceanWorld("tiny")
    for _ in range(20):
        world.step(Control(0.5, 0.0, 1.5), 1.0)
    img = map_image(world, 300)
    assert img.shape == (300, 300, 3) and img.dtype == np.uint8
    sand = np.array(REGION_RGB["plain"], float)
    # the tiny world is all plain: most of the map is a shade of sand
    ratio = img.reshape(-1, 3).astype(float) / sand
    assert np.mean(np.ptp(ratio, axis=1) < 0.15) > 0.5
    yellow = np.all(np.abs(img.astype(int) - OBJECT_RGB["glider"]) < 30, axis=2)
    assert yellow.sum() > 5  # the glider marker
    red_line = (img[..., 0] > 180) & (img[..., 1] < 80) & (img[..., 2] < 80)
    assert red_line.sum() > 20  # the trajectory, in red
    path = save_png(tmp_path / "m" / "map.png", img)
    assert iio.imread(path).shape == (300, 300, 3)
    world.close()


def test_frames_to_gif_mp4_and_webm(tmp_path):
    """GIF, and the codecs browsers play: H.264 in MP4, VP9 in WebM (odd sides padded to even ones)."""
    import av

    frames = [np.full((8, 8, 3), k * 20, np.uint8) for k in range(5)]
    gif = save_video(tmp_path / "a.gif", frames, fps=5, scale=2)
    assert iio.imread(gif).shape[0] == 5
    for name, codec in (("a.mp4", "h264"), ("a.webm", "vp9")):
        with av.open(str(save_video(tmp_path / name, frames, fps=5, scale=2))) as video:
            stream = video.streams.video[0]
            assert (stream.codec_context.name, stream.width, stream.height) == (codec, 16, 16)
            assert len(list(video.decode(stream))) == 5
    odd = [np.full((7, 9, 3), 100, np.uint8)] * 3
    with av.open(str(save_video(tmp_path / "odd.mp4", odd, fps=5, scale=1))) as video:
        assert (video.streams.video[0].width, video.streams.video[0].height) == (10, 8)
    with pytest.raises(ValueError, match=r"\.gif, \.mp4 or \.webm"):
        save_video(tmp_path / "a.avi", frames)


def test_cli_writes_a_map_and_a_gif(tmp_path, capsys):
    assert main(["tiny", "--seconds", "3", "--map-px", "200", "--out", str(tmp_path)]) == 0
    written = capsys.readouterr().out.split()
    assert [p.rsplit("/", 1)[1] for p in written] == ["tiny_map.png", "tiny_camera.gif"]


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (["--seconds", "nan"], "argument --seconds: expected 1 to 3600 seconds, got 'nan'"),
        (["--seconds", "1e9"], "expected 1 to 3600 seconds"),
        (["--map-px", "0"], "argument --map-px: expected a map edge from 16 to 8192 pixels, got '0'"),
        (["--seed", "-1"], "argument --seed: expected a seed"),
    ],
)
def test_cli_refuses_bad_options_with_exit_2(capsys, argv, fragment):
    with pytest.raises(SystemExit) as done:
        main(["tiny", *argv])
    assert done.value.code == 2 and fragment in capsys.readouterr().err


def test_cli_names_an_out_it_cannot_write(tmp_path, capsys):
    (tmp_path / "file").write_text("keep")
    assert main(["tiny", "--seconds", "1", "--map-px", "16", "--out", str(tmp_path / "file")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {tmp_path / 'file'}: cannot write the pictures: ") and err.count("\n") == 1


def test_reference_images_show_each_object_and_landscape():
    from sim.pictures import reference_images

    imgs = reference_images(64)
    assert set(imgs) == {"coral_reef", "glider", "warship", "plain", "hill", "canyon"}
    assert all(img.shape == (64, 64, 3) and img.dtype == np.uint8 for img in imgs.values())
    g = imgs["glider"].reshape(-1, 3).astype(int)
    assert np.sum((g[:, 0] > g[:, 2] + 60) & (g[:, 1] > g[:, 2] + 60)) > 10  # yellow
    assert imgs["plain"].mean() > 1.5 * imgs["hill"].mean()
