"""The paper's text style translation model (Wu et al. 2019, Section III-C, Fig. 5) and its Table IV ablations.

* Style encoder ``E_y``: one fully connected layer from the one-hot style label delta to y (``dim_y``). The
  **style auto-encoder** (the paper gives no equation; our reading): a second FC layer decodes y back to delta,
  with a cross-entropy loss, so y must carry the style (``style_autoencoder=false`` drops it: "W/O style AE").
* Content encoder ``E_z``: a two-layer LSTM whose initial hidden state (both layers) is ``tanh(W y)``; z is the
  top layer's last state.
* Generator ``G``: a one-layer LSTM started from ``[z, y]`` (hidden ``dim_z + dim_y``). Teacher-forced on x with
  its own style it gives the reconstructed hidden sequence h-bar; run free with the other style, feeding back the
  **Gumbel-softmax** relaxation of each sampled token (:mod:`irobotics.agents.common.gumbel`), it gives the
  transferred sequence h-hat (professor forcing, Lamb et al. 2016, as in Shen et al. 2017).
* Discriminator ``D`` (``discriminator=n_plus_1``): a TextCNN over hidden-state sequences with N+1 = 3 classes:
  reconstructed negative (0), reconstructed positive (1), transferred (2). D learns the three classes; G learns to
  make a sequence transferred *to* style s look like class s (cross-alignment, Shen et al. 2017 Section 4.2).
  ``discriminator=two`` is Shen et al.'s pair of binary discriminators D_s (real h-bar of style s vs h-hat
  transferred to s), the "cross-aligned auto-encoder" row of Table IV.
* **Cycle consistency** (Zhao et al. 2018): the relaxed transferred tokens are re-encoded with the target style
  and G, started from ``[z', y_source]``, must rebuild the source sentence (cross-entropy).
* **Language-model pretraining** (Ramachandran et al. 2017): before cross-aligned training, E_z (through a
  temporary output head) and G (started from ``[0, y]``) are trained as language models for ``pretrain_steps``.

Loss of E_y, E_z, G: ``L_rec + adv_weight L_adv + cycle_weight L_cyc + style_ae_weight L_styleAE``; D is
updated on its own loss. Inference: encode the source with its style, decode greedily from ``[z, y_target]``.
"""

from __future__ import annotations

import logging
from dataclasses import asdict
from typing import Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from irobotics.agents.common.bleu import corpus_bleu
from irobotics.agents.common.device import cpu_state, module_device
from irobotics.agents.common.gumbel import gumbel_softmax
from irobotics.agents.common.textcnn import TextCNN
from irobotics.agents.common.training import Batcher
from irobotics.agents.style_transfer.infill import NgramTable
from irobotics.agents.style_transfer.training import from_storage, quantize_, run_stage, to_storage
from irobotics.agents.style_transfer.translator import StyleTranslator
from irobotics.agents.style_transfer.vocab import BOS_ID, EOS_ID, PAD_ID, SPECIALS, Vocab, tokenize
from irobotics.errors import CheckpointError

log = logging.getLogger(__name__)

RECON_NEG, RECON_POS, TRANSFERRED = 0, 1, 2


class CrossAlignedNet(nn.Module):
    def __init__(self, vocab_size: int, emb_dim: int = 128, dim_y: int = 64, dim_z: int = 256, dropout: float = 0.2):
        super().__init__()
        self.dim_y, self.dim_z = dim_y, dim_z
        self.emb = nn.Embedding(vocab_size, emb_dim, padding_idx=PAD_ID)
        self.E_y = nn.Linear(2, dim_y)
        self.style_dec = nn.Linear(dim_y, 2)  # the style auto-encoder's decoder
        self.y_to_h = nn.Linear(dim_y, dim_z)
        self.E_z = nn.LSTM(emb_dim, dim_z, num_layers=2, batch_first=True, dropout=dropout)
        self.G = nn.LSTM(emb_dim, dim_z + dim_y, batch_first=True)
        self.proj = nn.Linear(dim_z + dim_y, vocab_size)
        self.enc_lm_head = nn.Linear(dim_z, vocab_size)  # used only by LM pretraining of E_z
        self.drop = nn.Dropout(dropout)

    # -- pieces -------------------------------------------------------------------------------------
    def style(self, labels: torch.Tensor) -> torch.Tensor:
        return self.E_y(F.one_hot(labels, 2).float())

    def encode_emb(self, x_emb: torch.Tensor, lengths: torch.Tensor, y: torch.Tensor, return_seq: bool = False):
        h0 = torch.tanh(self.y_to_h(y)).unsqueeze(0).repeat(2, 1, 1)
        c0 = torch.zeros_like(h0)
        packed = nn.utils.rnn.pack_padded_sequence(self.drop(x_emb), lengths.clamp(min=1).cpu(), batch_first=True, enforce_sorted=False)
        out, (h, _) = self.E_z(packed, (h0, c0))
        z = h[-1]
        if return_seq:
            seq, _ = nn.utils.rnn.pad_packed_sequence(out, batch_first=True, total_length=x_emb.shape[1])
            return z, seq
        return z

    def encode(self, ids: torch.Tensor, lengths: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
        return self.encode_emb(self.emb(ids), lengths, y)

    def teacher_force(self, h0: torch.Tensor, dec_in: torch.Tensor) -> torch.Tensor:
        """Hidden states ``[h0, h1 .. hT]`` ``(B, T + 1, H)`` of G fed the tokens ``dec_in`` (``<bos> x``)."""
        out, _ = self.G(self.drop(self.emb(dec_in)), (h0.unsqueeze(0), torch.zeros_like(h0).unsqueeze(0)))
        return torch.cat([h0.unsqueeze(1), out], 1)

    def free_run(self, h0: torch.Tensor, steps: int, tau: float, hard: bool) -> tuple[torch.Tensor, torch.Tensor]:
        """Professor-forcing free run: hidden states ``(B, steps + 1, H)`` and relaxed tokens ``(B, steps, V)``."""
        B = h0.shape[0]
        h, c = h0.unsqueeze(0), torch.zeros_like(h0).unsqueeze(0)
        inp = self.emb(torch.full((B, 1), BOS_ID, dtype=torch.long, device=h0.device))
        hs, soft = [h0], []
        for _ in range(steps):
            out, (h, c) = self.G(inp, (h, c))
            p = gumbel_softmax(self.proj(out[:, 0]), tau, hard)
            hs.append(out[:, 0])
            soft.append(p)
            inp = (p @ self.emb.weight).unsqueeze(1)
        return torch.stack(hs, 1), torch.stack(soft, 1)

    @torch.no_grad()
    def greedy(self, h0: torch.Tensor, max_len: int) -> torch.Tensor:
        B = h0.shape[0]
        h, c = h0.unsqueeze(0), torch.zeros_like(h0).unsqueeze(0)
        dev = h0.device
        tok = torch.full((B, 1), BOS_ID, dtype=torch.long, device=dev)
        out_ids = []
        done = torch.zeros(B, dtype=torch.bool, device=dev)
        banned = torch.zeros(self.proj.out_features, dtype=torch.bool, device=dev)
        banned[[PAD_ID, BOS_ID, SPECIALS.index("<mask>")]] = True
        for _ in range(max_len):
            out, (h, c) = self.G(self.emb(tok), (h, c))
            logits = self.proj(out[:, 0])
            logits[:, banned] = -1e9
            nxt = logits.argmax(-1)
            nxt[done] = PAD_ID
            out_ids.append(nxt)
            done |= nxt == EOS_ID
            tok = nxt.unsqueeze(1)
            if bool(done.all()):
                break
        return torch.stack(out_ids, 1) if out_ids else torch.zeros((B, 0), dtype=torch.long, device=dev)


class Discriminators(nn.Module):
    """``n_plus_1``: one 3-class TextCNN; ``two``: Shen et al.'s binary D_neg, D_pos (each real vs transferred)."""

    def __init__(self, kind: str, in_dim: int, filters: int, widths: Sequence[int], dropout: float = 0.5):
        super().__init__()
        self.kind = kind
        if kind == "n_plus_1":
            self.d = TextCNN(in_dim, 3, widths, filters, dropout)
        else:
            self.d = nn.ModuleList([TextCNN(in_dim, 1, widths, filters, dropout) for _ in range(2)])

    def d_loss(self, h_rec: torch.Tensor, rec_len, rec_style: torch.Tensor, h_tsf: torch.Tensor, tsf_len,
               tsf_style: torch.Tensor) -> torch.Tensor:
        """Discriminator loss (inputs already detached). ``tsf_style`` is the style each h-hat was transferred to."""
        if self.kind == "n_plus_1":
            return (F.cross_entropy(self.d(h_rec, rec_len), rec_style)
                    + F.cross_entropy(self.d(h_tsf, tsf_len), torch.full_like(tsf_style, TRANSFERRED)))
        loss = 0.0
        for s in (0, 1):
            real, fake = rec_style == s, tsf_style == s
            if real.any():
                r = self.d[s].logit(h_rec[real], rec_len[real])
                loss = loss + F.binary_cross_entropy_with_logits(r, torch.ones_like(r))
            if fake.any():
                f = self.d[s].logit(h_tsf[fake], tsf_len[fake])
                loss = loss + F.binary_cross_entropy_with_logits(f, torch.zeros_like(f))
        return loss

    def g_loss(self, h_tsf: torch.Tensor, tsf_len, tsf_style: torch.Tensor) -> torch.Tensor:
        """Generator's adversarial loss: a sequence transferred to s should pass as a reconstruction of style s."""
        if self.kind == "n_plus_1":
            return F.cross_entropy(self.d(h_tsf, tsf_len), tsf_style)
        loss = 0.0
        for s in (0, 1):
            fake = tsf_style == s
            if fake.any():
                g = self.d[s].logit(h_tsf[fake], tsf_len[fake])
                loss = loss + F.binary_cross_entropy_with_logits(g, torch.ones_like(g))
        return loss

    def classify(self, h: torch.Tensor, lengths) -> torch.Tensor:
        """n_plus_1 only: class logits ``(B, 3)``."""
        return self.d(h, lengths)


def decoder_io(ids: torch.Tensor, lengths: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Teacher-forcing input ``<bos> x`` and target ``x <eos>`` (padded) of a batch of padded token ids."""
    B = ids.shape[0]
    dec_in = torch.cat([torch.full((B, 1), BOS_ID, dtype=torch.long, device=ids.device), ids], 1)
    tgt = torch.cat([ids, torch.full((B, 1), PAD_ID, dtype=torch.long, device=ids.device)], 1)
    tgt[torch.arange(B, device=ids.device), lengths.to(ids.device)] = EOS_ID
    return dec_in, tgt


def token_nll(net: CrossAlignedNet, h: torch.Tensor, tgt: torch.Tensor) -> torch.Tensor:
    """Mean cross-entropy of G's next-token predictions from the hidden states ``h`` ``[h1 .. hT+1]``."""
    logits = net.proj(net.drop(h))
    return F.cross_entropy(logits.reshape(-1, logits.shape[-1]), tgt.reshape(-1), ignore_index=PAD_ID)


def style_ae_loss(net: CrossAlignedNet, labels: torch.Tensor) -> torch.Tensor:
    """The style auto-encoder: E_y's code for each label, decoded back to that label (cross-entropy)."""
    both = torch.cat([labels, 1 - labels])
    return F.cross_entropy(net.style_dec(net.style(both)), both)


def autoencoder_losses(net: CrossAlignedNet, ids: torch.Tensor, lengths: torch.Tensor, labels: torch.Tensor,
                       cfg) -> dict[str, torch.Tensor]:
    """Warm-up of the auto-encoder alone (``ae_steps``): L_rec (+ L_styleAE), no discriminator, no transfer."""
    dec_in, tgt = decoder_io(ids, lengths)
    y = net.style(labels)
    z = net.encode(ids, lengths, y)
    out = {"rec": token_nll(net, net.teacher_force(torch.cat([z, y], 1), dec_in)[:, 1:], tgt)}
    out["sae"] = style_ae_loss(net, labels) if cfg.style_autoencoder else torch.zeros(())
    out["g"] = out["rec"] + cfg.style_ae_weight * out["sae"]
    return out


def cross_aligned_losses(net: CrossAlignedNet, disc: Discriminators, ids: torch.Tensor, lengths: torch.Tensor, labels: torch.Tensor,
                         cfg) -> dict[str, torch.Tensor]:
    """All losses of one batch (``ids``: padded tokens without BOS/EOS, ``labels`` 0/1). Keys: rec, adv, cyc, sae,
    d (the discriminator's loss on detached sequences) and g (the weighted total for E_y, E_z, G)."""
    T = ids.shape[1]
    dec_in, tgt = decoder_io(ids, lengths)
    y_src = net.style(labels)
    y_tgt = net.style(1 - labels)
    z = net.encode(ids, lengths, y_src)
    h_rec = net.teacher_force(torch.cat([z, y_src], 1), dec_in)  # (B, T + 2, H)
    rec = token_nll(net, h_rec[:, 1:], tgt)
    h_tsf, soft = net.free_run(torch.cat([z, y_tgt], 1), T + 1, cfg.gumbel_tau, cfg.straight_through)
    seq_len = lengths + 2  # h0 + one state per token + the <eos> step
    out = {"rec": rec}
    out["d"] = disc.d_loss(h_rec.detach(), seq_len, labels, h_tsf.detach(), seq_len, 1 - labels)
    out["adv"] = disc.g_loss(h_tsf, seq_len, 1 - labels)
    if cfg.cycle_weight > 0:
        soft_emb = soft[:, :T] @ net.emb.weight
        z2 = net.encode_emb(soft_emb, lengths, y_tgt)
        out["cyc"] = token_nll(net, net.teacher_force(torch.cat([z2, y_src], 1), dec_in)[:, 1:], tgt)
    else:
        out["cyc"] = torch.zeros(())
    out["sae"] = style_ae_loss(net, labels) if cfg.style_autoencoder else torch.zeros(())
    out["g"] = rec + cfg.adv_weight * out["adv"] + cfg.cycle_weight * out["cyc"] + cfg.style_ae_weight * out["sae"]
    return out


def pretrain_losses(net: CrossAlignedNet, ids: torch.Tensor, lengths: torch.Tensor, labels: torch.Tensor) -> dict[str, torch.Tensor]:
    """LM pretraining (Ramachandran et al. 2017): E_z predicts the next token through ``enc_lm_head``; G, started
    from ``[0, y]``, is a style-conditioned LM."""
    B = ids.shape[0]
    dec_in, tgt = decoder_io(ids, lengths)
    y = net.style(labels)
    _, seq = net.encode_emb(net.emb(dec_in), lengths + 1, y, return_seq=True)
    le = net.enc_lm_head(net.drop(seq))
    enc = F.cross_entropy(le.reshape(-1, le.shape[-1]), tgt.reshape(-1), ignore_index=PAD_ID)
    dec = token_nll(net, net.teacher_force(torch.cat([torch.zeros(B, net.dim_z, device=y.device), y], 1), dec_in)[:, 1:], tgt)
    return {"enc_lm": enc, "dec_lm": dec, "g": enc + dec}


class CrossAligned:
    """The trained paper model: ``transfer_tokens(token_lists, target) -> token_lists`` (greedy decoding)."""

    model = "cross_aligned"

    def __init__(self, vocab: Vocab, net: CrossAlignedNet, cfg: dict, max_len: int = 15):
        self.vocab, self.net, self.cfg, self.max_len = vocab, net.eval(), dict(cfg), max_len

    def to(self, device) -> "CrossAligned":
        """Translate on ``device`` (a ``torch.device`` or its name)."""
        self.net.to(device)
        return self

    @torch.no_grad()
    def transfer_ids(self, ids: torch.Tensor, lengths: torch.Tensor, target: int) -> torch.Tensor:
        B = ids.shape[0]
        dev = module_device(self.net)
        ids = ids.to(dev)
        src = torch.full((B,), 1 - target, dtype=torch.long, device=dev)
        z = self.net.encode(ids, lengths, self.net.style(src))
        return self.net.greedy(torch.cat([z, self.net.style(1 - src)], 1), self.cfg["max_gen_len"])

    def transfer_tokens(self, token_lists: Sequence[Sequence[str]], target: int) -> list[list[str]]:
        heads = [list(t[: self.max_len]) for t in token_lists]
        keep = [i for i, t in enumerate(heads) if t]
        out: list[list[str]] = [[] for _ in heads]
        if keep:
            ids, lengths = self.vocab.batch([heads[i] for i in keep])
            gen = self.transfer_ids(ids, lengths, target)
            for j, i in enumerate(keep):
                out[i] = self.vocab.words(gen[j].tolist())
        return out

    def tensors(self) -> dict[str, torch.Tensor]:
        sd = {k: v for k, v in self.net.state_dict().items() if not k.startswith("enc_lm_head.")}
        return to_storage(sd, "net.")

    def config(self) -> dict:
        return {"model": self.model, "max_len": self.max_len, "agent": self.cfg}

    @staticmethod
    def build_net(vocab_size: int, cfg: dict) -> CrossAlignedNet:
        return CrossAlignedNet(vocab_size, cfg["emb_dim"], cfg["dim_y"], cfg["dim_z"], cfg["dropout"])

    @classmethod
    def from_tensors(cls, vocab: Vocab, config: dict, tensors) -> "CrossAligned":
        cfg = config["agent"]
        net = cls.build_net(len(vocab), cfg)
        missing, unexpected = net.load_state_dict(from_storage(tensors, "net."), strict=False)
        if unexpected or any(not k.startswith("enc_lm_head.") for k in missing):
            raise CheckpointError(f"cross_aligned checkpoint: missing {missing}, unexpected {unexpected}")
        return cls(vocab, net, cfg, config["max_len"])


def train_cross_aligned(vocab: Vocab, data: dict, cfg, d, *, seed: int, run=None, progress: bool = True,
                        device: "torch.device | str" = "cpu"):
    """LM pretraining, then cross-aligned training with dev-set selection on ``device`` (the networks are
    initialised on the CPU, then moved; batches are cut on the CPU and moved); returns (StyleTranslator, info).

    Between the two, ``ae_steps`` steps train the auto-encoder alone (L_rec + L_styleAE; not in the paper: with
    700 cross-aligned steps and no warm-up the reconstruction stayed at 5.4 nats per token and the model ignored
    its input, self-BLEU 0.1). Model selection (every ``dev_every`` steps, and at the end): transfer
    ``dev_sentences`` dev sentences per style and score them with the model's *own* naive-Bayes classifier
    (``infill.NgramTable``, not the judge) and self-BLEU; the state with the best ``select_by`` score is kept
    (``gm``: the geometric mean of accuracy in % and self-BLEU; ``accuracy``: accuracy alone, which picks a
    collapsed model that writes one stock sentence per style).
    """


    # Subnormal floats appear in the LSTM/TextCNN gradients as training goes on and slowed the CPU backward
    # pass 3-4x (measured: 2 s -> 8 s per step without the style AE); flushing them to zero is harmless here.
    torch.set_flush_denormal(True)
    save_every = cfg.save_every

    train = data["train"]
    toks = [tokenize(s, d.max_len) for s in train.sentences]
    keep = [i for i, t in enumerate(toks) if t]
    ids_all, len_all = vocab.batch([toks[i] for i in keep])
    lab_all = torch.as_tensor(np.asarray(train.labels)[keep], dtype=torch.long)
    by_style = [torch.nonzero(lab_all == s).squeeze(1) for s in (0, 1)]
    table = NgramTable.build([np.array(vocab.ids(t), dtype=np.int64) for t in toks], train.labels, 2, 5)
    dev = data["dev"]
    dev_sets = [dev.of_style(s)[: cfg.dev_sentences] for s in (0, 1)]

    torch.manual_seed(seed)
    c = asdict(cfg)
    net = CrossAlignedNet(len(vocab), cfg.emb_dim, cfg.dim_y, cfg.dim_z, cfg.dropout)
    disc = Discriminators(cfg.discriminator, cfg.dim_z + cfg.dim_y, cfg.d_filters, cfg.d_widths)
    net.to(device)
    disc.to(device)
    g_params = [p for n, p in net.named_parameters() if not n.startswith("enc_lm_head.")]
    batchers = [Batcher(len(by_style[s]), cfg.batch_size, seed + 17 * s) for s in (0, 1)]

    def batch(k: int):
        idx = torch.cat([by_style[s][torch.as_tensor(batchers[s].indices(k))] for s in (0, 1)])
        L = len_all[idx]
        return ids_all[idx, : int(L.max())].to(device), L.to(device), lab_all[idx].to(device)

    info: dict = {"stages": {}}
    prior = run.load_train_state() if run is not None else None
    prior_stage = prior.get("stage") if prior else None
    if prior_stage in ("pretrain_done", "ae_done"):
        net.load_state_dict(prior["net"])
        info["stages"].update(prior.get("stages", {}))  # the finished stages' records (seconds) survive a kill

    def keep_stages() -> dict:
        return {"stages": dict(info["stages"])}

    def restore_stages(e: dict) -> None:
        info["stages"].update(e.get("stages", {}))

    if cfg.pretrain_steps > 0 and prior_stage not in ("pretrain_done", "autoencoder", "ae_done", "cross_aligned"):
        opt_p = torch.optim.Adam(net.parameters(), lr=1e-3)

        def pre_step(k: int) -> dict:
            ids, L, y = batch(k)
            losses = pretrain_losses(net, ids, L, y)
            opt_p.zero_grad()
            losses["g"].backward()
            nn.utils.clip_grad_norm_(net.parameters(), cfg.grad_clip)
            opt_p.step()
            return {k2: v.item() for k2, v in losses.items() if k2 != "g"}

        info["stages"]["pretrain"] = run_stage("pretrain", run, {"net": net}, {"opt": opt_p}, cfg.pretrain_steps, pre_step,
                                               save_every=save_every, progress=progress)
        if run is not None:  # the finished stage is the starting point of the next one after a kill
            run.save_train_state({"stage": "pretrain_done", "net": net.state_dict(), **keep_stages()})

    if cfg.ae_steps > 0 and prior_stage not in ("ae_done", "cross_aligned"):
        opt_a = torch.optim.Adam(g_params, lr=1e-3)

        def ae_step(k: int) -> dict:
            ids, L, y = batch(cfg.pretrain_steps + k)
            losses = autoencoder_losses(net, ids, L, y, cfg)
            opt_a.zero_grad()
            losses["g"].backward()
            nn.utils.clip_grad_norm_(g_params, cfg.grad_clip)
            opt_a.step()
            return {k2: v.item() for k2, v in losses.items() if k2 != "g"}

        info["stages"]["autoencoder"] = run_stage("autoencoder", run, {"net": net}, {"opt": opt_a}, cfg.ae_steps, ae_step,
                                                  save_every=save_every, progress=progress, extra=keep_stages,
                                                  restore_extra=restore_stages)
        if run is not None:
            run.save_train_state({"stage": "ae_done", "net": net.state_dict(), **keep_stages()})

    opt_g = torch.optim.Adam(g_params, lr=cfg.lr, betas=(0.5, 0.999))
    opt_d = torch.optim.Adam(disc.parameters(), lr=cfg.d_lr, betas=(0.5, 0.999))
    selection = {"best_step": 0, "best_acc": -1.0, "best_score": -1.0, "select_by": cfg.select_by, "history": []}
    best_state = {"net": cpu_state(net)}

    def dev_score(step: int) -> None:
        net.eval()
        model = CrossAligned(vocab, net, c, d.max_len)
        accs, bleus = [], []
        for s in (0, 1):
            outs = [" ".join(t) for t in model.transfer_tokens([tokenize(x, d.max_len) for x in dev_sets[s]], 1 - s)]
            p = table.proba([np.array(vocab.ids(o.split()), dtype=np.int64) for o in outs])
            accs.append(float(((p >= 0.5) == (1 - s)).mean()))
            bleus.append(corpus_bleu(outs, [[r] for r in dev_sets[s]]))
        acc, bleu = float(np.mean(accs)), float(np.mean(bleus))
        selection["history"].append({"step": step, "own_classifier_acc": acc, "self_bleu": bleu})
        log.info("[dev] step %d: own-classifier accuracy %.3f, self-BLEU %.1f", step, acc, bleu)
        score = acc if cfg.select_by == "accuracy" else float(np.sqrt(max(acc, 0.0) * 100 * max(bleu, 0.0)))
        if score > selection["best_score"]:
            selection.update(best_step=step, best_acc=acc, best_bleu=bleu, best_score=score)
            best_state["net"] = cpu_state(net)
        net.train()
        disc.train()

    def step(k: int) -> dict:
        ids, L, y = batch(cfg.pretrain_steps + cfg.ae_steps + k)
        losses = cross_aligned_losses(net, disc, ids, L, y, cfg)
        opt_g.zero_grad()
        losses["g"].backward()  # also reaches D's weights through L_adv: cleared before D's own backward
        opt_d.zero_grad()
        losses["d"].backward()
        nn.utils.clip_grad_norm_(disc.parameters(), cfg.grad_clip)
        nn.utils.clip_grad_norm_(g_params, cfg.grad_clip)
        opt_d.step()
        opt_g.step()
        return {k2: float(v.detach()) for k2, v in losses.items() if k2 != "g"}

    def on_step(k: int) -> None:
        if k % cfg.dev_every == 0 or k == cfg.steps:
            dev_score(k)

    def restore(e: dict) -> None:
        restore_stages(e)
        selection.update(e["selection"])
        best_state["net"] = e["best"]

    info["stages"]["cross_aligned"] = run_stage(
        "cross_aligned", run, {"net": net, "disc": disc}, {"g": opt_g, "d": opt_d}, cfg.steps, step, save_every=save_every,
        progress=progress, on_step=on_step, extra=lambda: {"selection": selection, "best": best_state["net"], **keep_stages()},
        restore_extra=restore)
    if cfg.steps == 0:
        dev_score(0)
    net.load_state_dict(best_state["net"])
    quantize_(net.eval())
    info["selection"] = selection
    info["seconds_total"] = sum(s["seconds"] for s in info["stages"].values())
    model = CrossAligned(vocab, net, c, d.max_len)
    translator = StyleTranslator(vocab, model, judge_checkpoint=d.judge_checkpoint, max_tokens=d.max_tokens)
    return translator, info
