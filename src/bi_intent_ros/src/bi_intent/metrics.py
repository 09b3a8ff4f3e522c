"""Table I metrics: per-frame accuracy, support-weighted precision and F1, confusion matrix,
and the early fraction of a trajectory after which the prediction stays correct."""


def score(y_true, y_pred, labels):
    """Frames whose true label is not in `labels` (e.g. "" = no target) are skipped. A class
    never predicted has precision 0. Percentages; confusion rows = true, columns = predicted."""
    labels = list(labels)
    idx = {l: i for i, l in enumerate(labels)}
    if len(y_true) != len(y_pred):
        raise ValueError(f"y_true has {len(y_true)} labels, y_pred {len(y_pred)}")
    conf = [[0] * len(labels) for _ in labels]
    n = correct = 0
    for t, p in zip(y_true, y_pred):
        if t not in idx:
            continue
        n += 1
        if p == t:
            correct += 1
        if p in idx:
            conf[idx[t]][idx[p]] += 1
    if n == 0:
        return {"accuracy": 0.0, "precision": 0.0, "f1": 0.0, "confusion": conf, "frames": 0}
    prec_w = f1_w = 0.0
    for i in range(len(labels)):
        support = sum(conf[i])
        predicted = sum(conf[r][i] for r in range(len(labels)))
        tp = conf[i][i]
        prec = tp / predicted if predicted else 0.0
        rec = tp / support if support else 0.0
        f1 = 2 * prec * rec / (prec + rec) if prec + rec > 0 else 0.0
        prec_w += support * prec
        f1_w += support * f1
    return {"accuracy": 100.0 * correct / n, "precision": 100.0 * prec_w / n, "f1": 100.0 * f1_w / n,
            "confusion": conf, "frames": n}


def early_fraction(y_true, y_pred):
    """Smallest k/N such that every frame from k on is predicted correctly (frames without a
    true label count as correct); 1.0 when the last labelled frame is wrong or N = 0."""
    n = len(y_true)
    if n == 0:
        return 1.0
    k = n
    for j in range(n - 1, -1, -1):
        if y_true[j] and y_pred[j] != y_true[j]:
            break
        k = j
    return k / n
