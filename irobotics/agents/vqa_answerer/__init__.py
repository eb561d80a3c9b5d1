"""An easy-VQA answerer: a small CNN on the image and a bag of words of the question, fused into one of easy-VQA's 13
answers (:mod:`~irobotics.agents.vqa_answerer.model`, trained by :mod:`~irobotics.agents.vqa_answerer.train` on
easy-VQA's training split only; the data and the grammar's oracle are :mod:`irobotics.datasets.easy_vqa`)."""
