"""The seq2seq model with attention of the robot's chit-chat (Wu et al. 2019, Section III-C, their ref. [43]).

* Encoder: word embeddings -> one bidirectional LSTM layer (``hidden // 2`` per direction); its final states
  (both directions concatenated) start the decoder.
* Decoder: an LSTM over ``[embedding of the previous word; previous attentional state]`` (input feeding).
  At step ``t`` the attention weights are ``a_t = softmax_s(h_t^T W_a e_s)`` over the encoder outputs ``e_s``
  (Luong et al. 2015, "general" score; padded positions masked), the context ``c_t = sum_s a_ts e_s``, the
  attentional state ``h~_t = tanh(W_c [c_t; h_t])`` and ``p(y_t | y_<t, x) = softmax(W_o h~_t)``.
* Training: cross-entropy of the reference reply under teacher forcing (:meth:`Seq2Seq.loss`);
  inference: batched greedy decoding (:meth:`Seq2Seq.greedy`), never the same word twice in a row.
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F


class Seq2Seq(nn.Module):
    def __init__(self, vocab_size: int, embed: int, hidden: int, dropout: float, pad: int):
        super().__init__()
        self.pad, self.hidden = pad, hidden
        self.embed = nn.Embedding(vocab_size, embed, padding_idx=pad)
        self.encoder = nn.LSTM(embed, hidden // 2, batch_first=True, bidirectional=True)
        self.decoder = nn.LSTMCell(embed + hidden, hidden)
        self.attn = nn.Linear(hidden, hidden, bias=False)  # W_a
        self.combine = nn.Linear(2 * hidden, hidden)  # W_c
        self.out = nn.Linear(hidden, vocab_size)  # W_o
        self.drop = nn.Dropout(dropout)

    def encode(self, src: torch.Tensor, lengths: torch.Tensor):
        emb = self.drop(self.embed(src))
        packed = nn.utils.rnn.pack_padded_sequence(emb, lengths.clamp(min=1).cpu(), batch_first=True, enforce_sorted=False)
        out, (h, c) = self.encoder(packed)
        out, _ = nn.utils.rnn.pad_packed_sequence(out, batch_first=True, total_length=src.shape[1])
        state = (torch.cat([h[0], h[1]], -1), torch.cat([c[0], c[1]], -1))
        mask = src != self.pad
        mask[:, 0] |= ~mask.any(1)  # an empty prompt attends to its first (padding) position
        return out, state, mask

    def _step(self, word: torch.Tensor, feed: torch.Tensor, state, enc: torch.Tensor, keys: torch.Tensor, mask: torch.Tensor):
        h, c = self.decoder(torch.cat([self.drop(self.embed(word)), feed], -1), state)
        scores = torch.bmm(keys, h.unsqueeze(2)).squeeze(2).masked_fill(~mask, float("-inf"))
        a = torch.softmax(scores, -1)
        ctx = torch.bmm(a.unsqueeze(1), enc).squeeze(1)
        att = torch.tanh(self.combine(torch.cat([ctx, h], -1)))
        return self.out(self.drop(att)), att, (h, c), a

    def forward(self, src, src_len, tgt_in):
        """Logits ``(B, T, V)`` of the teacher-forced decoder over ``tgt_in`` (``<bos>`` + reply)."""
        enc, state, mask = self.encode(src, src_len)
        keys = self.attn(enc)
        feed = enc.new_zeros(src.shape[0], self.hidden)
        logits = []
        for t in range(tgt_in.shape[1]):
            lg, feed, state, _ = self._step(tgt_in[:, t], feed, state, enc, keys, mask)
            logits.append(lg)
        return torch.stack(logits, 1)

    def loss(self, src, src_len, tgt_in, tgt_out, label_smoothing: float = 0.0) -> torch.Tensor:
        logits = self(src, src_len, tgt_in)
        return F.cross_entropy(logits.reshape(-1, logits.shape[-1]), tgt_out.reshape(-1), ignore_index=self.pad,
                               label_smoothing=label_smoothing)

    @torch.no_grad()
    def greedy(self, src, src_len, bos: int, eos: int, max_len: int, banned: tuple[int, ...] = ()) -> tuple[torch.Tensor, torch.Tensor]:
        """Greedy token ids ``(B, <= max_len)`` (``eos`` ends a row) and the attention weights ``(B, T_out, T_in)``."""
        enc, state, mask = self.encode(src, src_len)
        keys = self.attn(enc)
        B = src.shape[0]
        feed = enc.new_zeros(B, self.hidden)
        word = torch.full((B,), bos, dtype=torch.long, device=src.device)
        out, attn = [], []
        done = torch.zeros(B, dtype=torch.bool, device=src.device)
        rows = torch.arange(B, device=src.device)
        for t in range(max_len):
            lg, feed, state, a = self._step(word, feed, state, enc, keys, mask)
            for b in banned:
                lg[:, b] = float("-inf")
            if t >= 1:  # never the same word twice in a row
                lg[rows, out[-1]] = float("-inf")
            word = lg.argmax(-1)
            word = torch.where(done, torch.full_like(word, eos), word)
            out.append(word)
            attn.append(a)
            done |= word == eos
            if bool(done.all()):
                break
        return torch.stack(out, 1), torch.stack(attn, 1)
