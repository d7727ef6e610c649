"""The multi-task recurrent network of Section 3.3: embedding, one recurrent layer, one head per slot."""

from __future__ import annotations

import numpy as np
import torch
from torch import nn
from torch.nn.utils.rnn import pack_padded_sequence, pad_packed_sequence

from hri.errors import InputError
from hri.verbal.dataset import tokenize

PAD, UNK = "<pad>", "<unk>"
CELLS = {"rnn": nn.RNN, "gru": nn.GRU, "lstm": nn.LSTM}


class TokenEncoder:
    """Maps token lists to padded index tensors; unknown words map to ``<unk>``.

    tokens: the vocabulary, index 0 is ``<pad>`` and index 1 is ``<unk>``.
    max_len: longer inputs keep their first ``max_len`` tokens.
    """

    def __init__(self, tokens: list[str], max_len: int = 24):
        if tokens[:2] != [PAD, UNK]:
            raise InputError("token vocabulary must start with <pad>, <unk>")
        self.tokens = list(tokens)
        self.index = {t: i for i, t in enumerate(self.tokens)}
        self.max_len = max_len

    @classmethod
    def fit(cls, token_lists, max_len: int = 24) -> "TokenEncoder":
        """Vocabulary of every token seen in ``token_lists``, sorted."""
        seen = sorted({t for toks in token_lists for t in toks} - {PAD, UNK})
        return cls([PAD, UNK, *seen], max_len)

    def encode(self, token_lists: list[list[str]]) -> tuple[torch.Tensor, torch.Tensor]:
        """(indices (B, T) int64 zero-padded, lengths (B,) int64 >= 1). Empty inputs become one <unk>."""
        rows = [[self.index.get(t, 1) for t in toks[: self.max_len]] or [1] for toks in token_lists]
        lengths = torch.tensor([len(r) for r in rows], dtype=torch.int64)
        out = torch.zeros((len(rows), int(lengths.max()) if rows else 1), dtype=torch.int64)
        for i, r in enumerate(rows):
            out[i, : len(r)] = torch.tensor(r, dtype=torch.int64)
        return out, lengths


POOLINGS = ("max", "attention")


class CommandNet(nn.Module):
    """Embedding -> one recurrent layer (rnn | gru | lstm, uni- or bidirectional) -> one linear head per slot.

    The outputs of the forward and backward directions are concatenated per word and pooled over
    the words (padding excluded): ``max`` takes the element-wise maximum, ``attention`` a softmax-
    weighted sum with one learned score per word. The pooled vector (with dropout while training)
    feeds every head. Softmax is applied by the loss / at decoding.
    """

    def __init__(self, vocab_size: int, slot_classes: dict[str, int], cell: str = "lstm",
                 bidirectional: bool = True, embed_dim: int = 64, hidden_dim: int = 96, dropout: float = 0.0,
                 pooling: str = "max"):
        super().__init__()
        if cell not in CELLS:
            raise InputError(f"cell must be one of {sorted(CELLS)}, got {cell!r}")
        if pooling not in POOLINGS:
            raise InputError(f"pooling must be one of {list(POOLINGS)}, got {pooling!r}")
        self.cell, self.bidirectional, self.pooling = cell, bidirectional, pooling
        self.embedding = nn.Embedding(vocab_size, embed_dim, padding_idx=0)
        self.rnn = CELLS[cell](embed_dim, hidden_dim, batch_first=True, bidirectional=bidirectional)
        feat = hidden_dim * (2 if bidirectional else 1)
        self.score = nn.Linear(feat, 1) if pooling == "attention" else None
        self.dropout = nn.Dropout(dropout)  # on the pooled features, training only
        self.heads = nn.ModuleDict({slot: nn.Linear(feat, n) for slot, n in slot_classes.items()})

    def forward(self, tokens: torch.Tensor, lengths: torch.Tensor) -> dict[str, torch.Tensor]:
        """tokens (B, T) int64, lengths (B,) -> {slot: logits (B, n_classes)}."""
        if bool((lengths == tokens.shape[1]).all()):  # no padding (e.g. one command): nothing to pack or mask
            out, _ = self.rnn(self.embedding(tokens))
            mask = None
        else:
            packed = pack_padded_sequence(self.embedding(tokens), lengths.cpu(), batch_first=True, enforce_sorted=False)
            out, _ = self.rnn(packed)
            out, _ = pad_packed_sequence(out, batch_first=True)  # (B, T, directions * hidden)
            mask = torch.arange(out.shape[1])[None, :] < lengths[:, None]
        if self.score is None:
            feat = (out if mask is None else out.masked_fill(~mask[..., None], float("-inf"))).amax(dim=1)
        else:
            scores = self.score(out).squeeze(-1)
            weights = (scores if mask is None else scores.masked_fill(~mask, float("-inf"))).softmax(dim=1)
            feat = (weights[..., None] * out).sum(dim=1)
        feat = self.dropout(feat)
        return {slot: head(feat) for slot, head in self.heads.items()}


class CommandEnsemble(nn.Module):
    """Several CommandNets of one architecture trained from different seeds; each slot's output is
    the mean of the members' log-probabilities (so the argmax is the ensemble's decision)."""

    def __init__(self, members: list[CommandNet]):
        super().__init__()
        if not members:
            raise InputError("an ensemble needs at least one member")
        self.members = nn.ModuleList(members)

    def forward(self, tokens: torch.Tensor, lengths: torch.Tensor) -> dict[str, torch.Tensor]:
        """tokens (B, T) int64, lengths (B,) -> {slot: mean log-probabilities (B, n_classes)}."""
        outs = [m(tokens, lengths) for m in self.members]
        return {s: torch.stack([o[s].log_softmax(-1) for o in outs]).mean(0) for s in outs[0]}


def count_parameters(model: nn.Module) -> int:
    """Number of trainable parameters."""
    return sum(p.numel() for p in model.parameters() if p.requires_grad)


@torch.inference_mode()
def predict_indices(model: CommandNet | CommandEnsemble, encoder: TokenEncoder, texts: list[str],
                    batch_size: int = 1024) -> dict[str, np.ndarray]:
    """{slot: predicted class index (N,)} for raw texts."""
    model.eval()
    slots = (model.members[0] if isinstance(model, CommandEnsemble) else model).heads
    out = {s: [] for s in slots}
    for i in range(0, len(texts), batch_size):
        tokens, lengths = encoder.encode([tokenize(t) for t in texts[i:i + batch_size]])
        for s, logits in model(tokens, lengths).items():
            out[s].append(logits.argmax(-1).numpy())
    return {s: np.concatenate(v) if v else np.zeros(0, np.int64) for s, v in out.items()}
