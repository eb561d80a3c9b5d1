"""The VQG networks of Wu et al. 2019, Section III-D (Fig. 6): image encoder E_I, latent encoder E_z,
generator G and the discriminators D1 (professor forcing) and D2 (image-question relatedness).

* :class:`ImageEncoder` (E_I): VGG-style 3x3 conv blocks with 2x2 max-pooling, then ``fc1`` + ReLU
  (the paper: VGG16 up to fc1, 4096, frozen) and a trainable FC to the 512-d image feature. The conv
  blocks and fc1 are pretrained on the scene graphs' attributes (:class:`AttributeHead`) and frozen.
* Gumbel-softmax (:func:`irobotics.agents.common.gumbel.gumbel_softmax`, Jang et al. 2017, the paper's [28])
  relaxes the categorical latents, always with the guard :data:`LATENT_NOISE_CLAMP`; :func:`kl_uniform` is
  the KL of the categorical posterior from the uniform prior.
* :class:`LatentEncoder` (E_z): one-layer LSTM over the question, started from the image feature; its
  last hidden state gives K categorical latents (reparameterised by Gumbel-softmax).
* :class:`Generator` (G): one-layer LSTM whose initial state is a projection of ``[z, image feature]``
  (the same context is also fed with every input token, which keeps the conditioning strong); it
  runs teacher-forced on ground-truth tokens or free-running on its own relaxed tokens (the paper's
  "previous logits with continuous relaxation": ``softmax(logits / soft_tau)``, by default
  straight-through, i.e. the one-hot argmax forward with the softmax's gradient).
* D1 (:func:`sequence_discriminator`, the shared :class:`~irobotics.agents.common.textcnn.TextCNN`): widths 2,
  3, 4 over a sequence of hidden states, max over time; it tells teacher-forced from free-running hidden
  sequences (professor forcing, Lamb et al. 2016).
* :class:`RelatednessD` (D2): token CNN -> LSTM; the last LSTM state is dot-multiplied with the image
  feature; real = (ground-truth question, its image), fake = (generated question, image) and
  (ground-truth question of another image, image).
"""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.nn import functional as F

from irobotics.agents.common import vocab as _common
from irobotics.agents.common.gumbel import gumbel_softmax
from irobotics.agents.common.textcnn import TextCNN
from irobotics.agents.common.vocab import BOS, EOS, PAD, UNK


class Vocab(_common.Vocab):
    """The question vocabulary (:mod:`irobotics.agents.common.vocab`): ``<pad> <bos> <eos> <unk>``, then the words."""

    specials = (PAD, BOS, EOS, UNK)

    def decode(self, ids) -> str:
        """The question up to ``<eos>``, its final ``?`` attached to the last word."""
        text = " ".join(self.words(ids))
        return text[:-2] + "?" if text.endswith(" ?") else text


# -- image encoder ---------------------------------------------------------------------------------
class ImageEncoder(nn.Module):
    """conv blocks (conv3x3 + batch norm + ReLU, 2x2 max-pool) -> flatten -> fc1 (+ReLU) [frozen after
    pretraining] -> FC ``feature`` (+ReLU). Batch norm (as in torchvision's ``vgg16_bn``) makes the short
    pretraining converge; frozen, it uses its running statistics."""

    def __init__(self, blocks, fc1: int, feature: int, image_size: int):
        super().__init__()
        layers, c = [], 3
        for widths in blocks:
            for w in widths:
                layers += [nn.Conv2d(c, w, 3, padding=1, bias=False), nn.BatchNorm2d(w), nn.ReLU(inplace=True)]
                c = w
            layers.append(nn.MaxPool2d(2))
        self.features = nn.Sequential(*layers)
        side = image_size // (2 ** len(blocks))
        if side < 1:
            raise ValueError(f"image_size {image_size} is too small for {len(blocks)} pooling blocks")
        self.fc1 = nn.Linear(c * side * side, fc1)
        self.fc = nn.Linear(fc1, feature)
        self.image_size = image_size

    def fc1_features(self, x: torch.Tensor) -> torch.Tensor:
        """uint8 (B, H, W, 3) or float (B, 3, H, W) in [0, 1] -> fc1 activations (B, fc1), on the encoder's device
        (the images are moved there first)."""
        x = x.to(self.fc1.weight.device)
        if x.dtype == torch.uint8:
            x = x.permute(0, 3, 1, 2).float() / 255.0
        return F.relu(self.fc1(self.features(x - 0.5).flatten(1)))

    def project(self, fc1: torch.Tensor) -> torch.Tensor:
        return F.relu(self.fc(fc1))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.project(self.fc1_features(x))


class AttributeHead(nn.Module):
    """Pretraining head on fc1: scene type, category presence, and per category colour / count / slot."""

    def __init__(self, fc1: int, n_scenes: int, n_cats: int, n_colours: int, max_count: int, max_slots: int):
        super().__init__()
        self.sizes = (n_scenes, n_cats, n_cats * n_colours, n_cats * max_count, n_cats * max_slots)
        self.dims = (n_cats, n_colours, max_count, max_slots)
        self.out = nn.Linear(fc1, sum(self.sizes))

    def forward(self, h: torch.Tensor):
        n_cats, n_col, n_cnt, n_slot = self.dims
        s, p, col, cnt, slot = torch.split(self.out(h), self.sizes, dim=1)
        B = h.shape[0]
        return s, p, col.view(B, n_cats, n_col), cnt.view(B, n_cats, n_cnt), slot.view(B, n_cats, n_slot)


# -- latent ----------------------------------------------------------------------------------------
LATENT_NOISE_CLAMP = (1e-10, 1.0 - 1e-7)  # the Gumbel guard of every VQG sample (irobotics.agents.common.gumbel)


def kl_uniform(logits: torch.Tensor, free_bits: float = 0.0) -> torch.Tensor:
    """KL(q || uniform) summed over the K variables, mean over the batch; logits (B, K, C).

    With ``free_bits`` > 0 each variable's batch-mean KL below that many nats is not penalised
    (Kingma et al. 2016), which keeps the decoder from ignoring z early in training.
    """
    logq = F.log_softmax(logits, -1)
    per_var = (logq.exp() * (logq + math.log(logits.shape[-1]))).sum(-1).mean(0)
    return per_var.clamp(min=free_bits).sum() if free_bits > 0 else per_var.sum()


def prior_sample(n: int, k: int, c: int, generator: torch.Generator | None = None, tau: float | None = None) -> torch.Tensor:
    """Samples of the uniform categorical prior, flattened to (n, k * c): one-hot, or with ``tau`` the
    Gumbel-softmax relaxation of a uniform categorical at that temperature (what G saw in training)."""
    if tau is None:
        idx = torch.randint(0, c, (n, k), generator=generator)
        return F.one_hot(idx, c).float().flatten(1)
    return gumbel_softmax(torch.zeros(n, k, c), tau, generator=generator, clamp=LATENT_NOISE_CLAMP).flatten(1)


class LatentEncoder(nn.Module):
    """E_z: LSTM over the question started from the image feature -> (B, K, C) logits."""

    def __init__(self, vocab: int, embed: int, hidden: int, feature: int, k: int, c: int):
        super().__init__()
        self.emb = nn.Embedding(vocab, embed)
        self.init = nn.Linear(feature, 2 * hidden)
        self.lstm = nn.LSTM(embed, hidden, batch_first=True)
        self.out = nn.Linear(hidden, k * c)
        self.k, self.c = k, c

    def forward(self, tokens: torch.Tensor, lengths: torch.Tensor, feat: torch.Tensor) -> torch.Tensor:
        h0, c0 = torch.tanh(self.init(feat)).chunk(2, -1)
        out, _ = self.lstm(self.emb(tokens), (h0[None].contiguous(), c0[None].contiguous()))
        last = out[torch.arange(len(tokens), device=out.device), lengths.to(out.device) - 1]
        return self.out(last).view(-1, self.k, self.c)


# -- generator -------------------------------------------------------------------------------------
class Generator(nn.Module):
    """G: one-layer LSTM started from a projection of ``[z, image feature]``."""

    def __init__(self, vocab: int, embed: int, hidden: int, feature: int, zdim: int):
        super().__init__()
        self.emb = nn.Embedding(vocab, embed)
        self.init = nn.Linear(zdim + feature, 2 * hidden)
        self.ctx = nn.Linear(zdim + feature, embed)
        self.cell = nn.LSTMCell(2 * embed, hidden)
        self.out = nn.Linear(hidden, vocab)
        self.zdim = zdim

    def _start(self, z: torch.Tensor | None, feat: torch.Tensor):
        cond = feat if z is None else torch.cat([z, feat], -1)
        h0, c0 = torch.tanh(self.init(cond)).chunk(2, -1)
        return (h0.contiguous(), c0.contiguous()), self.ctx(cond)

    def teacher_forced(self, inputs: torch.Tensor, z: torch.Tensor | None, feat: torch.Tensor):
        """inputs (B, T) = [BOS, w_1..w_{T-1}] -> logits (B, T, V), hidden states (B, T, H)."""
        (h, c), ctx = self._start(z, feat)
        e = self.emb(inputs)
        hs = []
        for t in range(inputs.shape[1]):
            h, c = self.cell(torch.cat([e[:, t], ctx], -1), (h, c))
            hs.append(h)
        hs = torch.stack(hs, 1)
        return self.out(hs), hs

    def free_running(self, z: torch.Tensor | None, feat: torch.Tensor, steps: int, bos: int, soft_tau: float,
                     straight_through: bool = True):
        """Feed back relaxed tokens: returns logits (B, T, V), token vectors (B, T, V), hidden (B, T, H).

        The token vector is ``softmax(logits / soft_tau)``; with ``straight_through`` its forward value
        is the one-hot argmax (what greedy decoding feeds back) and its gradient the softmax's, so D1
        and D2 cannot tell generated from real tokens by their softness alone.
        """
        (h, c), ctx = self._start(z, feat)
        x = self.emb.weight[bos].expand(len(feat), -1)
        logits, probs, hs = [], [], []
        for _ in range(steps):
            h, c = self.cell(torch.cat([x, ctx], -1), (h, c))
            lg = self.out(h)
            p = F.softmax(lg / soft_tau, -1)
            if straight_through:
                p = torch.zeros_like(p).scatter_(-1, p.argmax(-1, keepdim=True), 1.0) - p.detach() + p
            x = p @ self.emb.weight
            logits.append(lg)
            probs.append(p)
            hs.append(h)
        return torch.stack(logits, 1), torch.stack(probs, 1), torch.stack(hs, 1)

    @torch.no_grad()
    def decode(self, z: torch.Tensor | None, feat: torch.Tensor, steps: int, bos: int, eos: int,
               sample: bool = False, temperature: float = 1.0, generator: torch.Generator | None = None) -> torch.Tensor:
        """Discrete decoding (argmax or sampling): token ids (B, T) and the mean log-probability per
        token (end token included) of each decoded question under G, shape (B,)."""
        (h, c), ctx = self._start(z, feat)
        dev = feat.device
        tok = torch.full((len(feat),), bos, dtype=torch.long, device=dev)
        out = []
        done = torch.zeros(len(feat), dtype=torch.bool, device=dev)
        logp = torch.zeros(len(feat), device=dev)
        n = torch.zeros(len(feat), device=dev)
        for _ in range(steps):
            h, c = self.cell(torch.cat([self.emb(tok), ctx], -1), (h, c))
            lg = self.out(h)
            if sample:  # drawn where the generator lives (the CPU for a seeded one: the same draws on every device)
                p = F.softmax(lg / temperature, -1)
                where = generator.device if generator is not None else dev
                tok = torch.multinomial(p.to(where), 1, generator=generator).squeeze(1).to(dev)
            else:
                tok = lg.argmax(-1)
            lp = F.log_softmax(lg, -1).gather(1, tok[:, None]).squeeze(1)
            logp += torch.where(done, torch.zeros_like(lp), lp)
            n += (~done).float()
            tok = torch.where(done, torch.full_like(tok, eos), tok)
            out.append(tok)
            done |= tok == eos
            if bool(done.all()):
                break
        return torch.stack(out, 1), logp / n.clamp(min=1)


# -- discriminators --------------------------------------------------------------------------------
def sequence_discriminator(hidden: int, filters: int, widths=(2, 3, 4)) -> TextCNN:
    """D1: a TextCNN of widths (2, 3, 4) over (B, T, hidden) hidden sequences, valid convolutions, no dropout,
    max over time (ties share the gradient) -> one logit (:meth:`~irobotics.agents.common.textcnn.TextCNN.logit`)."""
    return TextCNN(hidden, 1, widths, filters, dropout=0.0, wide=False, split_ties=True)


class RelatednessD(nn.Module):
    """D2: tokens (ids or probability vectors) -> CNN -> LSTM; last state . W image feature."""

    def __init__(self, vocab: int, embed: int, filters: int, hidden: int, feature: int):
        super().__init__()
        self.emb = nn.Embedding(vocab, embed)
        self.conv = nn.Conv1d(embed, filters, 3, padding=1)
        self.lstm = nn.LSTM(filters, hidden, batch_first=True)
        self.img = nn.Linear(feature, hidden)
        self.bias = nn.Parameter(torch.zeros(()))
        self.hidden = hidden

    def forward(self, tokens: torch.Tensor, mask: torch.Tensor, feat: torch.Tensor) -> torch.Tensor:
        """tokens: (B, T) ids or (B, T, V) probabilities; mask (B, T) in [0, 1]; feat (B, F)."""
        e = self.emb(tokens) if tokens.dtype == torch.long else tokens @ self.emb.weight
        x = F.relu(self.conv((e * mask[..., None]).transpose(1, 2))).transpose(1, 2) * mask[..., None]
        _, (h, _) = self.lstm(x)
        return (h[-1] * self.img(feat)).sum(-1) / math.sqrt(self.hidden) + self.bias
