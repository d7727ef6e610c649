"""Verbal commands (paper Section 3.3): text or speech -> task parameters.

`CommandParser` (parser.py) runs the shipped Bi-LSTM multi-task network; `RuleParser` (rules.py)
is the keyword baseline; `CommandGenerator` (dataset.py, drawing the template families of
families.py from the phrases of phrases.py) builds the training data from the slot vocabulary in
data/vocabulary.toml; `SpeechRecognizer` (speech.py) transcribes audio.
"""
