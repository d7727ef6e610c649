"""`FrameShare`: describers of one frame with extractors that describe frames alike compute it once;
`TemplateCache`: template features on disk."""

import numpy as np
import pytest

from hri.errors import InputError
from hri.perception.asift import Asift
from hri.perception.describe import FrameShare, make_describer
from hri.perception.features import Kaze, Rescaled, Sift


class Counting(Sift):
    """SIFT that counts its frame descriptions (its own detect_and_compute: no frame_key)."""

    calls = 0

    def detect_and_compute(self, gray, mask=None):
        Counting.calls += 1
        return super().detect_and_compute(gray, mask)


def test_frame_keys_name_exactly_what_a_frame_costs():
    assert Asift().frame_key() == Sift().frame_key()  # asift describes frames with its base SIFT
    assert Asift(contrastThreshold=0.03).frame_key() == Sift(contrastThreshold=0.03).frame_key() != Sift().frame_key()
    assert Asift(base="orb").frame_key() != Sift().frame_key()
    assert Kaze(threshold=0.002).frame_key() != Kaze().frame_key()
    assert Rescaled(Sift(), 0.5).frame_key() not in (Sift().frame_key(), Rescaled(Sift(), 0.6).frame_key())
    assert Counting().frame_key() is None and Asift(base=Counting()).frame_key() is None


def test_sift_and_asift_share_a_frame_and_get_the_same_features(astronaut):
    share = FrameShare()
    sift, asift = (make_describer(d, frame_share=share) for d in ("sift", "asift"))
    gray = astronaut.gray
    alone = make_describer("asift").describe(gray)
    first, second = sift.describe(gray), asift.describe(gray)
    for f in (first, second):
        np.testing.assert_array_equal(f.xy, alone.xy)
        np.testing.assert_array_equal(f.descriptors, alone.descriptors)
    assert first.descriptors is not second.descriptors  # each describer gets its own arrays
    wall, cpu = share.reused_s()  # the asift call was served: what SIFT's description cost
    assert wall > 0 and cpu >= 0 and share.reused_s() == (0.0, 0.0)


def test_a_new_frame_a_mask_or_another_configuration_is_described_again(astronaut):
    share = FrameShare()
    base = Counting()
    one, two = (make_describer(Asift(base=base), frame_share=share) for _ in range(2))
    one.describe(astronaut.gray)
    two.describe(astronaut.gray)
    assert Counting.calls == 2  # no frame_key: never shared
    sift, few = make_describer("sift", frame_share=share), make_describer("sift", nfeatures=20, frame_share=share)
    gray = astronaut.gray.copy()
    n = len(sift.describe(gray))
    assert len(few.describe(gray)) == 20 < n  # another configuration
    gray[:40] = 0
    assert len(sift.describe(gray)) != n  # another frame, same array object
    mask = np.zeros_like(gray)
    mask[100:300, 100:300] = 255
    masked = sift.describe(gray, mask)
    assert len(masked) < n and (masked.xy >= 99).all() and (masked.xy <= 301).all()


def test_frame_share_must_be_a_frame_share():
    with pytest.raises(InputError, match="frame_share must be a FrameShare"):
        make_describer("sift", frame_share={})


def test_template_features_come_back_from_the_disk_cache_bit_for_bit(astronaut, tmp_path, monkeypatch):
    from hri.perception import describe

    monkeypatch.setenv("HRI_CACHE_DIR", "off")
    fresh = make_describer("asift", tilts=(1.0, 2.0), template_max_side=128).describe_template(astronaut.gray)
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path))
    calls = []
    real = describe.Describer._describe_template
    monkeypatch.setattr(describe.Describer, "_describe_template", lambda self, g: calls.append(1) or real(self, g))
    cold, warm = (make_describer("asift", tilts=(1.0, 2.0), template_max_side=128).describe_template(astronaut.gray)
                  for _ in range(2))
    assert len(calls) == 1 and len(list((tmp_path / "template-features").glob("*.npz"))) == 1
    for f in ("xy", "descriptors", "level", "view"):
        for got in (cold, warm):
            assert getattr(got, f).dtype == getattr(fresh, f).dtype
            np.testing.assert_array_equal(getattr(got, f), getattr(fresh, f))
    make_describer("asift", tilts=(1.0, 2.0), template_max_side=160).describe_template(astronaut.gray)
    make_describer("asift", tilts=(1.0, 2.0), template_max_side=128).describe_template(astronaut.gray[::-1].copy())
    assert len(calls) == 3  # another describer parameter, another image: new entries
    for path in (tmp_path / "template-features").glob("*.npz"):
        path.write_bytes(b"broken")
    again = make_describer("asift", tilts=(1.0, 2.0), template_max_side=128).describe_template(astronaut.gray)
    assert len(calls) == 4 and np.array_equal(again.descriptors, fresh.descriptors)


def test_a_users_extractor_is_never_cached(astronaut, tmp_path, monkeypatch):
    monkeypatch.setenv("HRI_CACHE_DIR", str(tmp_path))
    make_describer(Counting()).describe_template(astronaut.gray)
    make_describer(Asift(base=Counting(), tilts=(1.0,))).describe_template(astronaut.gray)
    assert not (tmp_path / "template-features").exists()


def test_kaze_describes_frames_with_three_octaves_and_templates_with_four(astronaut, monkeypatch):
    monkeypatch.setenv("HRI_CACHE_DIR", "off")
    kaze = Kaze()
    assert (kaze.opencv.getNOctaves(), kaze.opencv_template.getNOctaves()) == (3, 4)
    same = Kaze(frame_nOctaves=None)
    assert same.opencv is same.opencv_template and same.opencv.getNOctaves() == 4
    assert Kaze(nOctaves=3, frame_nOctaves=None).frame_key() == kaze.frame_key() != same.frame_key()
    with pytest.raises(InputError, match="unknown parameter.*frame_nOctaves"):
        Kaze(frame_octaves=3)
    with pytest.raises(InputError, match="invalid parameters"):
        Kaze(frame_nOctaves="three")
    gray = astronaut.gray
    ours = make_describer("kaze", template_max_side=192)
    four = make_describer(Kaze(frame_nOctaves=None), template_max_side=192)
    three = make_describer(Kaze(nOctaves=3, frame_nOctaves=None), template_max_side=192)
    np.testing.assert_array_equal(ours.describe_template(gray).descriptors, four.describe_template(gray).descriptors)
    np.testing.assert_array_equal(ours.describe(gray).descriptors, three.describe(gray).descriptors)
    assert len(ours.describe(gray)) != len(four.describe(gray))
    # asift over kaze describes its template views with kaze's template side too (and kaze's levels)
    views = make_describer("asift", base=Kaze(), tilts=(1.0,), template_max_side=192).describe_template(gray)
    np.testing.assert_array_equal(views.descriptors, make_describer(Kaze(frame_nOctaves=None), template_max_side=192
                                                                    ).describe_template(gray).descriptors)
