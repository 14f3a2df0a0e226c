"""render_png.py INPUT OUT.png [PRESET]: the README's Python example as a program.

    PYTHONPATH=build/release/python python3 examples/python/render_png.py ct_folder ct.png ct-bone
"""

import sys

import lucent


def main(argv):
    if len(argv) not in (3, 4):
        print(__doc__.strip().splitlines()[0], file=sys.stderr)
        return 1
    try:
        volume = lucent.open(argv[1])  # volume.array: the voxels as a (z, y, x) NumPy view
        image = lucent.render(volume, view="left", size=(512, 512),
                              **({"preset": argv[3]} if len(argv) == 4 else {}))
        lucent.save_png(image, argv[2])
    except lucent.Error as error:
        print(error, file=sys.stderr)
        return error.exit_code
    print("wrote %s (%dx%d)" % (argv[2], image.shape[1], image.shape[0]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
