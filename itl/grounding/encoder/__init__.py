"""A label-free vision encoder for the learner's eyes: trained by self-supervision (SimCLR) on object patches
the simulator renders, shipped with the package (``weights.pt``, model card ``MODEL_CARD.md``).

The data flow reads from the modules: :mod:`.canvas` (a patch as the network sees it), :mod:`.network` (the
CNN), :mod:`.views` (the augmentations that decide what it is invariant to), :mod:`.patches` (training images
from the simulator, images only), :mod:`.settings` and :mod:`.training` (the contrastive loop), :mod:`.weights` (the file and its
checks), :mod:`.featurizer` (``get_featurizer("learned")``), :mod:`.card` (the model card); a whole run to a folder, with its
held-out separability, is :mod:`itl.experiments.thesis.encoder_run`."""
